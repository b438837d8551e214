// prism spectrum FILE.csv --illuminant A,D65,FL11 [--csv]
// Colorimetry of measured spectra: XYZ, Lab and linear sRGB / wRGB per
// column and illuminant.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "tools/commands.h"
#include "uplift/colorimetry.h"
#include "common/error.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {

void add_spectrum_command(CLI::App& app) {
  struct Options {
    std::string file;
    std::string illuminants = "D65";
    bool csv = false;
    std::string units;
    std::string observer = "cie1931-2";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "spectrum", "XYZ, CIELAB and linear sRGB/wRGB of every spectrum in a CSV under each illuminant");
  sub->add_option("file", opt->file, "spectra CSV (wavelength_nm,<name>,...)")->required();
  sub->add_option("--illuminant,-i", opt->illuminants,
                  "comma-separated CIE names or CSV paths; 'table1' = the 24 of the paper's Table 1")
      ->capture_default_str();
  sub->add_flag("--csv", opt->csv, "one CSV row per spectrum and illuminant");
  sub->add_option("--units", opt->units,
                  "the file's units when not nm and fractions: um (wavelengths), percent (reflectance), fraction "
                  "(reflectances above 2 as they are); comma-separated, e.g. um,percent");
  sub->add_option("--observer", opt->observer,
                  "cie1931-2, cie1964-10, cie2006-2, cie2006-10 or a CSV of three sensitivities (XYZ, Lab and "
                  "RGB for that observer)")
      ->capture_default_str();
  sub->callback([opt] {
    const Observer obs = observer(opt->observer);
    const SpectraTable table = read_spectra_csv(opt->file, SpectrumKind::Reflectance, SpectraUnits::parse(opt->units));
    const std::vector<std::string> names = split_illuminant_list(opt->illuminants);
    if (names.empty()) throw Error("--illuminant: empty list");
    std::vector<Illuminant> ils;
    for (const std::string& n : names) ils.push_back(illuminant(n));
    if (opt->csv)
      std::printf("name,illuminant,X,Y,Z,L,a,b,srgb_r,srgb_g,srgb_b,wrgb_r,wrgb_g,wrgb_b\n");
    for (const Illuminant& il : ils) {
      const SpectrumToRgb srgb(rgb_space(RgbSpaceId::SRGB), il, obs);
      const SpectrumToRgb wrgb(rgb_space(RgbSpaceId::WRGB), il, obs);
      const Colorimeter& cm = srgb.colorimeter();
      if (!opt->csv) std::printf("%s%s\n", il.name.c_str(), obs.name == "cie1931-2" ? "" : (" (" + obs.name + ")").c_str());
      for (size_t c = 0; c < table.names.size(); ++c) {
        const GridSpectrum g = table.spectrum(c).on_grid();
        const Vec3 xyz = cm.xyz(g), lab = xyz_to_lab(xyz, cm.white());
        const Vec3 s = srgb.rgb(g), w = wrgb.rgb(g);
        if (opt->csv) {
          std::printf("%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                      table.names[c].c_str(), il.name.c_str(), xyz[0], xyz[1], xyz[2], lab[0],
                      lab[1], lab[2], s[0], s[1], s[2], w[0], w[1], w[2]);
        } else {
          std::printf(
              "  %-24s XYZ %.5f %.5f %.5f  Lab %7.3f %8.3f %8.3f  sRGB %.5f %.5f %.5f  wRGB %.5f "
              "%.5f %.5f\n",
              table.names[c].c_str(), xyz[0], xyz[1], xyz[2], lab[0], lab[1], lab[2], s[0], s[1],
              s[2], w[0], w[1], w[2]);
        }
      }
    }
  });
}

}  // namespace prism::cli
