#include "uplift/uplifter.h"

#include <mutex>

#include "uplift/builtin_cubes.h"
#include "uplift/cube_file.h"
#include "common/error.h"
#include "uplift/moment_cube.h"
#include "uplift/sigmoid_cube.h"
#include "uplift/spectra_csv.h"

namespace prism {
std::unique_ptr<Uplifter> load_uplifter(const std::string& name_or_path, Interpolation interpolation) {
  std::string bytes;
  if (const std::string_view* b = builtin_cube(name_or_path)) {
    bytes.assign(b->data(), b->size());
  } else if (name_or_path.rfind("builtin-", 0) == 0) {
    throw Error("unknown built-in cube '" + name_or_path +
                "' (built in: builtin-sigmoid-srgb, builtin-sigmoid-wrgb, builtin-moment-srgb)");
  } else {
    bytes = read_text_file(name_or_path, size_t(4) << 30);
  }
  return uplifter_from_bytes(bytes, name_or_path, interpolation);
}

std::unique_ptr<Uplifter> uplifter_from_bytes(const std::string& bytes, const std::string& source,
                                              Interpolation interpolation) {
  const DecodedCube d = decode_cube(bytes, source);
  std::unique_ptr<Uplifter> up;
  if (d.header.model == CubeModel::Sigmoid) {
    auto cube = std::make_unique<SigmoidCube>(SigmoidCube::decode(bytes, source));
    cube->set_interpolation(interpolation);
    up = std::move(cube);
  } else {
    up = std::make_unique<MomentCube>(MomentCube::decode(bytes, source));
  }
  up->set_fitted_observer(cube_observer(d.header));
  return up;
}

}  // namespace prism
