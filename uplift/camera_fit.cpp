#include "uplift/camera_fit.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "uplift/builtin_data.h"
#include "uplift/spectra_csv.h"

namespace prism {

CameraFit fit_camera_to_xyz(const Observer& camera, const Illuminant& il) {
  const Colorimeter cam(il, camera), xyz(il);
  std::vector<Vec3> c, x;
  for (const char* file : {"reflectances/colorchecker_n_ohta.csv", "reflectances/cie_ces99.csv"}) {
    const SpectraTable t = parse_spectra_csv(*builtin::find_file(file), file, SpectrumKind::Reflectance);
    for (size_t k = 0; k < t.names.size(); ++k) {
      const GridSpectrum g = t.spectrum(k).on_grid();
      c.push_back(cam.xyz(g));
      x.push_back(xyz.xyz(g));
    }
  }
  // M = (Σ x cᵀ)(Σ c cᵀ)⁻¹.
  Mat3 a{}, b{};
  for (size_t i = 0; i < c.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) {
        a[size_t(r)][size_t(s)] += c[i][size_t(r)] * c[i][size_t(s)];
        b[size_t(r)][size_t(s)] += x[i][size_t(r)] * c[i][size_t(s)];
      }
  CameraFit f;
  f.camera_to_xyz = b * inverse(a);
  f.spectra = int(c.size());
  double sum = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double de = ciede2000(xyz_to_lab(f.camera_to_xyz * c[i], xyz.white()), xyz_to_lab(x[i], xyz.white()));
    sum += de;
    f.max_de00 = std::max(f.max_de00, de);
  }
  f.mean_de00 = sum / double(c.size());
  return f;
}

std::string CameraFit::describe(const std::string& illuminant) const {
  std::string s;
  char buf[64];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      std::snprintf(buf, sizeof buf, "%s%.6g", s.empty() ? "" : " ", camera_to_xyz[size_t(r)][size_t(k)]);
      s += buf;
    }
  std::snprintf(buf, sizeof buf, " (rows; least squares over %d atlas spectra under ", spectra);
  s += buf + illuminant;
  std::snprintf(buf, sizeof buf, ": residual mean %.3g, max %.3g CIEDE2000)", mean_de00, max_de00);
  return s + buf;
}

}  // namespace prism
