#include "uplift/colorimetry.h"

#include <cctype>
#include <cmath>

#include "common/error.h"

#include "uplift/builtin_data.h"
#include "uplift/spectra_csv.h"

namespace prism {

const Observer& cie1931() {
  static const Observer obs = [] {
    const char* file = "cie1931_2deg_xyz_cmf.csv";
    SpectraTable t = parse_spectra_csv(*builtin::find_file(file), std::string("builtin:") + file,
                                       SpectrumKind::Emission);
    Observer o;
    o.x = SampledSpectrum(t.wavelengths, t.columns[0], Extrapolation::Zero).on_grid();
    o.y = SampledSpectrum(t.wavelengths, t.columns[1], Extrapolation::Zero).on_grid();
    o.z = SampledSpectrum(t.wavelengths, t.columns[2], Extrapolation::Zero).on_grid();
    return o;
  }();
  return obs;
}

namespace {

Observer observer_from_table(const SpectraTable& t, const std::string& source, const std::string& name) {
  if (t.names.size() != 3)
    throw Error(source + ": an observer or camera needs exactly 3 sensitivity columns, found " +
                std::to_string(t.names.size()));
  Observer o;
  o.name = name;
  o.x = SampledSpectrum(t.wavelengths, t.columns[0], Extrapolation::Zero).on_grid();
  o.y = SampledSpectrum(t.wavelengths, t.columns[1], Extrapolation::Zero).on_grid();
  o.z = SampledSpectrum(t.wavelengths, t.columns[2], Extrapolation::Zero).on_grid();
  auto lower = [](std::string v) {
    for (char& c : v) c = char(std::tolower(static_cast<unsigned char>(c)));
    return v;
  };
  o.camera = !(lower(t.names[0]) == "x" && lower(t.names[1]) == "y" && lower(t.names[2]) == "z");
  const GridSpectrum* cols[3] = {&o.x, &o.y, &o.z};
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (double v : *cols[k]) sum += v;
    if (!(sum > 0))
      throw Error(source + ": column '" + t.names[size_t(k)] + "' has no response between " +
                  std::to_string(int(kLambdaMin)) + " and " + std::to_string(int(kLambdaMax)) + " nm");
  }
  return o;
}

}  // namespace

std::vector<std::string> builtin_observer_names() { return {"cie1931-2", "cie1964-10", "cie2006-2", "cie2006-10"}; }

Observer observer(const std::string& name_or_path) {
  std::string n = name_or_path;
  for (char& c : n) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (n == "cie1931-2") return cie1931();
  for (const std::string& b : builtin_observer_names()) {
    if (n != b) continue;
    const std::string file = "observers/" + b + ".csv";
    const std::string* text = builtin::find_file(file);
    if (!text) throw Error("internal: built-in observer " + file + " is missing");
    return observer_from_table(parse_spectra_csv(*text, "builtin:" + file, SpectrumKind::Emission), file, b);
  }
  if (name_or_path.find('/') == std::string::npos && name_or_path.find(".csv") == std::string::npos) {
    std::string list;
    for (const std::string& b : builtin_observer_names()) list += (list.empty() ? "" : ", ") + b;
    throw Error("unknown observer '" + name_or_path + "' (built in: " + list + "; or a CSV path)");
  }
  return observer_from_table(read_spectra_csv(name_or_path, SpectrumKind::Emission), name_or_path, name_or_path);
}

Colorimeter::Colorimeter(const Illuminant& il, const Observer& o) : Colorimeter(il.grid, o) {}

Colorimeter::Colorimeter(const GridSpectrum& s, const Observer& o) {
  double norm = 0;
  for (int i = 0; i < kGridCount; ++i) norm += s[i] * o.y[i];
  for (int i = 0; i < kGridCount; ++i) {
    w_[0][i] = s[i] * o.x[i] / norm;
    w_[1][i] = s[i] * o.y[i] / norm;
    w_[2][i] = s[i] * o.z[i] / norm;
  }
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (int i = 0; i < kGridCount; ++i) sum += w_[k][i];
    white_[k] = sum;
  }
}

Vec3 Colorimeter::xyz(const double* r) const {
  Vec3 v{0, 0, 0};
  for (int i = 0; i < kGridCount; ++i) {
    v[0] += w_[0][i] * r[i];
    v[1] += w_[1][i] * r[i];
    v[2] += w_[2][i] * r[i];
  }
  return v;
}

Vec3 Colorimeter::xyz(const GridSpectrum& r) const { return xyz(r.data()); }

Vec3 xyz_to_xyY(const Vec3& c) {
  const double s = c[0] + c[1] + c[2];
  if (s <= 0) return {0, 0, 0};
  return {c[0] / s, c[1] / s, c[1]};
}

Vec3 xyY_to_xyz(const Vec3& c) {
  // y < 0 is a real (imaginary-primary) chromaticity, e.g. ACES AP0's blue;
  // only y = 0 has no XYZ at finite Y.
  if (!(c[1] != 0)) return {0, 0, 0};
  return {c[0] * c[2] / c[1], c[2], (1 - c[0] - c[1]) * c[2] / c[1]};
}

Vec3 xyz_to_lab(const Vec3& xyz, const Vec3& white) {
  constexpr double eps = 216.0 / 24389.0, kappa = 24389.0 / 27.0;
  auto f = [](double t) { return t > eps ? std::cbrt(t) : (kappa * t + 16.0) / 116.0; };
  const double fx = f(xyz[0] / white[0]), fy = f(xyz[1] / white[1]), fz = f(xyz[2] / white[2]);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

double ciede2000(const Vec3& lab1, const Vec3& lab2) {
  constexpr double pi = 3.14159265358979323846;
  auto deg = [](double r) { return r * 180.0 / pi; };
  auto rad = [](double d) { return d * pi / 180.0; };
  const double L1 = lab1[0], a1 = lab1[1], b1 = lab1[2];
  const double L2 = lab2[0], a2 = lab2[1], b2 = lab2[2];
  const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);
  const double Cbar = 0.5 * (C1 + C2);
  const double Cbar7 = std::pow(Cbar, 7.0);
  const double G = 0.5 * (1.0 - std::sqrt(Cbar7 / (Cbar7 + std::pow(25.0, 7.0))));
  const double a1p = (1 + G) * a1, a2p = (1 + G) * a2;
  const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);
  auto hue = [&](double b, double ap) {
    if (b == 0 && ap == 0) return 0.0;
    double h = deg(std::atan2(b, ap));
    return h < 0 ? h + 360.0 : h;
  };
  const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);
  const double dLp = L2 - L1, dCp = C2p - C1p;
  double dhp = 0;
  if (C1p * C2p != 0) {
    dhp = h2p - h1p;
    if (dhp > 180) dhp -= 360;
    else if (dhp < -180) dhp += 360;
  }
  const double dHp = 2 * std::sqrt(C1p * C2p) * std::sin(rad(dhp / 2));
  const double Lbarp = 0.5 * (L1 + L2), Cbarp = 0.5 * (C1p + C2p);
  double hbarp = h1p + h2p;
  if (C1p * C2p != 0) {
    if (std::abs(h1p - h2p) <= 180) hbarp = 0.5 * (h1p + h2p);
    else if (h1p + h2p < 360) hbarp = 0.5 * (h1p + h2p + 360);
    else hbarp = 0.5 * (h1p + h2p - 360);
  }
  const double T = 1 - 0.17 * std::cos(rad(hbarp - 30)) + 0.24 * std::cos(rad(2 * hbarp)) +
                   0.32 * std::cos(rad(3 * hbarp + 6)) - 0.20 * std::cos(rad(4 * hbarp - 63));
  const double dtheta = 30 * std::exp(-std::pow((hbarp - 275) / 25, 2));
  const double Cbarp7 = std::pow(Cbarp, 7.0);
  const double RC = 2 * std::sqrt(Cbarp7 / (Cbarp7 + std::pow(25.0, 7.0)));
  const double Lm50 = (Lbarp - 50) * (Lbarp - 50);
  const double SL = 1 + 0.015 * Lm50 / std::sqrt(20 + Lm50);
  const double SC = 1 + 0.045 * Cbarp;
  const double SH = 1 + 0.015 * Cbarp * T;
  const double RT = -std::sin(rad(2 * dtheta)) * RC;
  const double tl = dLp / SL, tc = dCp / SC, th = dHp / SH;
  return std::sqrt(tl * tl + tc * tc + th * th + RT * tc * th);
}

}  // namespace prism
