#include "renderer/film/tonemap_agx.h"

#include <algorithm>
#include <cmath>

namespace prism::render {
namespace {

// The curve's parameters (docs/display-transforms.md, "AgX").
constexpr double kMidGrey = 0.18;
constexpr double kStopsBelow = 10.0, kStopsAbove = 6.5;
constexpr double kSlope = 2.4, kPower = 1.5;

struct Curve {
  double min_ev, max_ev, x_pivot, y_pivot, toe_scale, shoulder_scale;
  Curve() {
    min_ev = std::log2(kMidGrey) - kStopsBelow;
    max_ev = std::log2(kMidGrey) + kStopsAbove;
    x_pivot = kStopsBelow / (kStopsBelow + kStopsAbove);
    y_pivot = std::pow(kMidGrey, 1.0 / 2.4);
    // y = y_pivot + s·f(kSlope·(x − x_pivot)/s), f(t) = t / (1 + |t|^p)^(1/p):
    // the scale s of each side puts the curve through (0, 0) and (1, 1).
    auto scale = [](double run, double rise) {
      return kSlope * run / std::pow(std::pow(kSlope * run / rise, kPower) - 1.0, 1.0 / kPower);
    };
    toe_scale = scale(x_pivot, y_pivot);
    shoulder_scale = scale(1.0 - x_pivot, 1.0 - y_pivot);
  }
};

const Curve& curve() {
  static const Curve c;
  return c;
}

// Linear sRGB → inset Rec.2020, and outset Rec.2020 → linear sRGB: the
// Rec.2020 conversions multiplied with Blender's AgX inset / outset
// matrices (the products as published with the Blender-matching GLSL
// form, docs/display-transforms.md, "AgX"; rows: output components).
constexpr double kInset[3][3] = {{0.54490813676363087053, 0.37377945959812267119, 0.081384976686407536266},
                                 {0.14044005884001287035, 0.75410959864013760045, 0.10543358536857773485},
                                 {0.088827411851915368603, 0.17887712465043811023, 0.73224999956948382528}};
constexpr double kOutset[3][3] = {{1.9645509602733325934, -0.85585845117807513559, -0.10886710826831608324},
                                  {-0.29932243390911083839, 1.3264510741502356555, -0.027084020983874825605},
                                  {-0.16436833806080403409, -0.23822464068860595117, 1.402665347143271889}};

}  // namespace

double agx_sigmoid(double x) {
  const Curve& c = curve();
  const double s = x < c.x_pivot ? c.toe_scale : c.shoulder_scale;
  const double t = kSlope * (x - c.x_pivot) / s;
  return c.y_pivot + s * t / std::pow(1.0 + std::pow(std::abs(t), kPower), 1.0 / kPower);
}

void agx_display(const float rgb[3], float out[3]) {
  const Curve& c = curve();
  double v[3];
  for (int r = 0; r < 3; ++r) {
    double acc = 0;
    // Negatives (and NaN) clipped; a floor keeps log2 finite (2^-40 is far
    // below the encoding's 0, 2^-12.5).
    for (int k = 0; k < 3; ++k) acc += kInset[r][k] * std::max(double(rgb[k]) > 0 ? double(rgb[k]) : 0.0, 1e-12);
    const double x = std::clamp((std::log2(acc) - c.min_ev) / (c.max_ev - c.min_ev), 0.0, 1.0);
    v[r] = std::pow(agx_sigmoid(x), 2.4);
  }
  for (int r = 0; r < 3; ++r) {
    double acc = 0;
    for (int k = 0; k < 3; ++k) acc += kOutset[r][k] * v[k];
    out[r] = float(std::clamp(acc, 0.0, 1.0));
  }
}

}  // namespace prism::render
