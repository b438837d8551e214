// Build step: fits the built-in cubes with the project's own fitters and
// writes them to the folder given, for embedding into prism (see
// tools/CMakeLists.txt). builtin-sigmoid-srgb and -wrgb: 64^3 under the
// spaces' whites; builtin-moment-srgb: 32^3 seeded with the ColorChecker.
#include <cstdio>
#include <string>

#include "uplift/builtin_data.h"
#include "common/error.h"
#include "uplift/moment_fit.h"
#include "uplift/sigmoid_fit.h"
#include "uplift/spectra_csv.h"

using namespace prism;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_builtin_cubes OUTPUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  try {
    for (RgbSpaceId space : {RgbSpaceId::SRGB, RgbSpaceId::WRGB}) {
      SigmoidFitOptions o;
      o.space = space;
      o.res = 64;
      SigmoidFitStats st;
      const SigmoidCube cube = fit_sigmoid_cube(o, &st);
      const std::string path = dir + "/sigmoid-" + rgb_space(space).name + ".cube";
      write_file_atomically(path, cube.encode());
      std::printf("%s: %.1f s, %zu gamut-mapped\n", path.c_str(), st.seconds, st.gamut_mapped);
    }
    MomentFitOptions o;
    o.res = 32;
    o.constraints = parse_spectra_csv(*builtin::find_file("reflectances/colorchecker_n_ohta.csv"),
                                      "builtin:colorchecker_n_ohta.csv", SpectrumKind::Reflectance);
    o.constraints_source = "builtin:colorchecker_n_ohta.csv";
    MomentFitReport rep;
    const MomentCube cube = fit_moment_cube(o, &rep);
    const std::string path = dir + "/moment-srgb.cube";
    write_file_atomically(path, cube.encode());
    std::printf("%s: %.1f s\n", path.c_str(), rep.seconds_total);
  } catch (const Error& e) {
    std::fprintf(stderr, "make_builtin_cubes: %s\n", e.what());
    return 1;
  }
  return 0;
}
