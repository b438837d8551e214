// The optics catalogue: each dispersion formula reproduces its source's
// n_d and Abbe number, each metal table its published values, and the
// KHR_materials_dispersion formula its defining properties.
#include <doctest/doctest.h>

#include "renderer/scene/optics_catalogue.h"

using namespace prism::render;

namespace {
// Fraunhofer lines (nm).
constexpr float kD = 587.5618f, kF = 486.1327f, kC = 656.2725f;
}  // namespace

TEST_CASE("catalogue dielectrics reproduce their published n_d and Abbe number") {
  struct Expect {
    const char* name;
    double nd, vd;
  };
  // n_d, V_d from the SCHOTT data sheets (N-BK7, F2), Malitson 1965 (fused
  // silica); water: the handbook n_D = 1.3330 at 20 °C (Daimon & Masumura's
  // fit gives 1.3334 at the d line) and V_d ≈ 55.7.
  const Expect expect[] = {{"N-BK7", 1.51680, 64.17}, {"F2", 1.62004, 36.37}, {"fused-silica", 1.45846, 67.8},
                           {"water", 1.3330, 55.7}};
  for (const Expect& e : expect) {
    const int i = find_dielectric(e.name);
    REQUIRE(i >= 0);
    const double nd = dielectric_ior(i, kD), nf = dielectric_ior(i, kF), nc = dielectric_ior(i, kC);
    INFO(std::string(e.name) << " n_d " << nd << " V_d " << (nd - 1) / (nf - nc));
    CHECK(nd == doctest::Approx(e.nd).epsilon(4e-4).scale(0));
    CHECK((nd - 1) / (nf - nc) == doctest::Approx(e.vd).epsilon(0.01).scale(0));
  }
  CHECK(find_dielectric("bk7") == find_dielectric("N-BK7"));
  CHECK(find_dielectric("glass") == -1);
  CHECK(dielectric_names() == "N-BK7, F2, fused-silica, water");
}

TEST_CASE("catalogue conductors interpolate the published tables") {
  float eta, k;
  conductor_ior(find_conductor("gold"), 616.8f, eta, k);  // a Johnson & Christy row
  CHECK(eta == doctest::Approx(0.21f).scale(0));
  CHECK(k == doctest::Approx(3.272f).scale(0));
  conductor_ior(find_conductor("Al"), 510.0f, eta, k);  // between McPeak's 500 and 520 nm rows
  CHECK(eta == doctest::Approx(0.657f).epsilon(0.01).scale(0));
  CHECK(k == doctest::Approx(5.428f).epsilon(0.01).scale(0));
  conductor_ior(find_conductor("Ag"), 300.0f, eta, k);  // below the table: its first row
  CHECK(eta == doctest::Approx(0.10f).scale(0));
  CHECK(find_conductor("Cu") >= 0);
  CHECK(find_conductor("brass") == -1);
  CHECK(conductor_names() == "Au, Ag, Cu, Al");
}

TEST_CASE("KHR_materials_dispersion: the Abbe formula has n(587.56) = ior and (n_d - 1)/(n_F - n_C) = 20/dispersion") {
  for (float ior : {1.33f, 1.5f, 1.9f})
    for (float v : {20.0f, 36.37f, 64.17f}) {
      const float d = 20.0f / v;
      CHECK(abbe_ior(ior, d, kD) == doctest::Approx(ior).epsilon(1e-5).scale(0));
      CHECK((ior - 1) / (abbe_ior(ior, d, kF) - abbe_ior(ior, d, kC)) == doctest::Approx(v).epsilon(1e-3).scale(0));
    }
  CHECK(abbe_ior(1.5f, 0.0f, 400.0f) == 1.5f);
}
