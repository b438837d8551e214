#include "renderer/scene/optics_catalogue.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>

namespace prism::render {

namespace {

bool same_name(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// ---- Dielectrics: Sellmeier n²(λ) − 1 = Σ B_i λ² / (λ² − C_i), λ in µm. ----
struct Sellmeier {
  const char* name;
  std::initializer_list<const char*> aliases;
  double B[4], C[4];  // unused terms B = 0
};

const Sellmeier kDielectrics[] = {
    // SCHOTT optical glass data sheet N-BK7 (SCHOTT AG, 2014; n_d = 1.51680,
    // V_d = 64.17).
    {"N-BK7", {"BK7", "nbk7"}, {1.03961212, 0.231792344, 1.01046945, 0}, {0.00600069867, 0.0200179144, 103.560653, 1}},
    // SCHOTT optical glass data sheet F2 (n_d = 1.62004, V_d = 36.37).
    {"F2", {"flint"}, {1.34533359, 0.209073176, 0.937357162, 0}, {0.00997743871, 0.0470450767, 111.886764, 1}},
    // I. H. Malitson, "Interspecimen comparison of the refractive index of
    // fused silica", J. Opt. Soc. Am. 55, 1205-1209 (1965) (n_d = 1.4585).
    {"fused-silica", {"fused_silica", "silica", "SiO2", "quartz-glass"},
     {0.6961663, 0.4079426, 0.8974794, 0},
     {0.0684043 * 0.0684043, 0.1162414 * 0.1162414, 9.896161 * 9.896161, 1}},
    // M. Daimon and A. Masumura, "Measurement of the refractive index of
    // distilled water from the near-infrared region to the ultraviolet
    // region", Appl. Opt. 46, 3811-3820 (2007), 20.0 °C fit (n_d = 1.3330).
    {"water", {"H2O"},
     {5.684027565e-1, 1.726177391e-1, 2.086189578e-2, 1.130748688e-1},
     {5.101829712e-3, 1.821153936e-2, 2.620722293e-2, 1.069792721e1}},
};
constexpr int kDielectricCount = int(sizeof kDielectrics / sizeof kDielectrics[0]);

// ---- Conductors: tabulated η, k. ----
struct NkPoint {
  float lambda, eta, k;  // nm
};
struct Conductor {
  const char* name;
  std::initializer_list<const char*> aliases;
  const NkPoint* table;
  int size;
};

// P. B. Johnson and R. W. Christy, "Optical constants of the noble metals",
// Phys. Rev. B 6, 4370-4379 (1972), doi:10.1103/PhysRevB.6.4370 (room
// temperature; the rows from 354 to 892 nm, wavelengths as converted from
// the paper's photon energies by the refractiveindex.info database, CC0).
const NkPoint kGold[] = {
    {354.2f, 1.50f, 1.866f}, {367.9f, 1.48f, 1.895f}, {381.5f, 1.46f, 1.933f}, {397.4f, 1.47f, 1.952f},
    {413.3f, 1.46f, 1.958f}, {430.5f, 1.45f, 1.948f}, {450.9f, 1.38f, 1.914f}, {471.4f, 1.31f, 1.849f},
    {495.9f, 1.04f, 1.833f}, {520.9f, 0.62f, 2.081f}, {548.6f, 0.43f, 2.455f}, {582.1f, 0.29f, 2.863f},
    {616.8f, 0.21f, 3.272f}, {659.5f, 0.14f, 3.697f}, {704.5f, 0.13f, 4.103f}, {756.0f, 0.14f, 4.542f},
    {821.1f, 0.16f, 5.083f}, {892.0f, 0.17f, 5.663f}};
const NkPoint kSilver[] = {
    {354.2f, 0.10f, 1.419f}, {367.9f, 0.07f, 1.657f}, {381.5f, 0.05f, 1.864f}, {397.4f, 0.05f, 2.070f},
    {413.3f, 0.05f, 2.275f}, {430.5f, 0.04f, 2.462f}, {450.9f, 0.04f, 2.657f}, {471.4f, 0.05f, 2.869f},
    {495.9f, 0.05f, 3.093f}, {520.9f, 0.05f, 3.324f}, {548.6f, 0.06f, 3.586f}, {582.1f, 0.05f, 3.858f},
    {616.8f, 0.06f, 4.152f}, {659.5f, 0.05f, 4.483f}, {704.5f, 0.04f, 4.838f}, {756.0f, 0.03f, 5.242f},
    {821.1f, 0.04f, 5.727f}, {892.0f, 0.04f, 6.312f}};
const NkPoint kCopper[] = {
    {354.2f, 1.37f, 1.916f}, {367.9f, 1.36f, 1.975f}, {381.5f, 1.33f, 2.045f}, {397.4f, 1.32f, 2.116f},
    {413.3f, 1.28f, 2.207f}, {430.5f, 1.25f, 2.305f}, {450.9f, 1.24f, 2.397f}, {471.4f, 1.25f, 2.483f},
    {495.9f, 1.22f, 2.564f}, {520.9f, 1.18f, 2.608f}, {548.6f, 1.02f, 2.577f}, {582.1f, 0.70f, 2.704f},
    {616.8f, 0.30f, 3.205f}, {659.5f, 0.22f, 3.747f}, {704.5f, 0.21f, 4.205f}, {756.0f, 0.24f, 4.665f},
    {821.1f, 0.26f, 5.180f}, {892.0f, 0.30f, 5.768f}};
// K. M. McPeak et al., "Plasmonic films can easily be better: rules and
// recipes", ACS Photonics 2, 326-333 (2015), doi:10.1021/ph5004237
// (thermally evaporated, template-stripped Al; every 20 nm of the 5 nm
// table, rounded to 3 decimals).
const NkPoint kAluminium[] = {
    {340, 0.267f, 3.550f}, {360, 0.300f, 3.776f}, {380, 0.336f, 4.003f}, {400, 0.375f, 4.226f},
    {420, 0.418f, 4.447f}, {440, 0.464f, 4.669f}, {460, 0.515f, 4.888f}, {480, 0.568f, 5.106f},
    {500, 0.626f, 5.320f}, {520, 0.688f, 5.536f}, {540, 0.754f, 5.746f}, {560, 0.829f, 5.958f},
    {580, 0.909f, 6.165f}, {600, 0.992f, 6.369f}, {620, 1.088f, 6.567f}, {640, 1.190f, 6.759f},
    {660, 1.304f, 6.942f}, {680, 1.426f, 7.116f}, {700, 1.560f, 7.274f}, {720, 1.707f, 7.414f},
    {740, 1.872f, 7.528f}, {760, 2.054f, 7.599f}, {780, 2.232f, 7.604f}, {800, 2.374f, 7.523f},
    {820, 2.410f, 7.369f}, {840, 2.302f, 7.226f}};

#define PRISM_TABLE(t) t, int(sizeof t / sizeof t[0])
const Conductor kConductors[] = {
    {"Au", {"gold"}, PRISM_TABLE(kGold)},
    {"Ag", {"silver"}, PRISM_TABLE(kSilver)},
    {"Cu", {"copper"}, PRISM_TABLE(kCopper)},
    {"Al", {"aluminium", "aluminum"}, PRISM_TABLE(kAluminium)},
};
#undef PRISM_TABLE
constexpr int kConductorCount = int(sizeof kConductors / sizeof kConductors[0]);

template <class T, int N>
int find_in(const T (&list)[N], std::string_view name) {
  for (int i = 0; i < N; ++i) {
    if (same_name(list[i].name, name)) return i;
    for (const char* a : list[i].aliases)
      if (same_name(a, name)) return i;
  }
  return -1;
}

template <class T, int N>
std::string names_of(const T (&list)[N]) {
  std::string s;
  for (int i = 0; i < N; ++i) s += (i ? ", " : "") + std::string(list[i].name);
  return s;
}

}  // namespace

int find_dielectric(std::string_view name) { return find_in(kDielectrics, name); }
int find_conductor(std::string_view name) { return find_in(kConductors, name); }
std::string dielectric_names() { return names_of(kDielectrics); }
std::string conductor_names() { return names_of(kConductors); }
int dielectric_count() { return kDielectricCount; }
int conductor_count() { return kConductorCount; }
std::string_view dielectric_name(int i) { return i >= 0 && i < kDielectricCount ? kDielectrics[i].name : ""; }
std::string_view conductor_name(int i) { return i >= 0 && i < kConductorCount ? kConductors[i].name : ""; }

float dielectric_ior(int index, float lambda_nm) {
  if (index < 0 || index >= kDielectricCount) return 1.5f;
  const Sellmeier& s = kDielectrics[index];
  const double l2 = double(lambda_nm) * double(lambda_nm) * 1e-6;  // µm²
  double n2 = 1;
  for (int i = 0; i < 4; ++i) n2 += s.B[i] * l2 / (l2 - s.C[i]);
  return float(std::sqrt(std::max(1.0, n2)));
}

void conductor_ior(int index, float lambda_nm, float& eta, float& k) {
  eta = 1, k = 0;
  if (index < 0 || index >= kConductorCount) return;
  const Conductor& c = kConductors[index];
  const NkPoint* t = c.table;
  if (lambda_nm <= t[0].lambda) {
    eta = t[0].eta, k = t[0].k;
    return;
  }
  if (lambda_nm >= t[c.size - 1].lambda) {
    eta = t[c.size - 1].eta, k = t[c.size - 1].k;
    return;
  }
  int i = 1;
  while (t[i].lambda < lambda_nm) ++i;
  const float w = (lambda_nm - t[i - 1].lambda) / (t[i].lambda - t[i - 1].lambda);
  eta = t[i - 1].eta + w * (t[i].eta - t[i - 1].eta);
  k = t[i - 1].k + w * (t[i].k - t[i - 1].k);
}

}  // namespace prism::render
