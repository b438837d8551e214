#include "uplift/moments.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "uplift/colorimetry.h"
#include "uplift/fast_math.h"

namespace prism {
namespace {

constexpr double kPi = 3.14159265358979323846;
using cplx = std::complex<double>;

// Moments of a piecewise-linear signal given by knots (phase, value).
std::vector<double> moments_of_knots(const std::vector<double>& phi,
                                     const std::vector<double>& val, int count) {
  std::vector<double> c(count, 0.0);
  for (size_t s = 0; s + 1 < phi.size(); ++s) {
    const double a = phi[s], b = phi[s + 1];
    if (!(b > a)) continue;
    const double ga = val[s], gb = val[s + 1];
    const double slope = (gb - ga) / (b - a);
    c[0] += 0.5 * (ga + gb) * (b - a);
    for (int j = 1; j < count; ++j) {
      // ∫ (ga + slope (φ - a)) cos(jφ) dφ = [g sin(jφ)/j + slope cos(jφ)/j²]_a^b
      const double sb = std::sin(j * b), sa = std::sin(j * a);
      const double cb = std::cos(j * b), ca = std::cos(j * a);
      c[j] += (gb * sb - ga * sa) / j + slope * (cb - ca) / (double(j) * j);
    }
  }
  for (double& v : c) v /= kPi;
  return c;
}

// Bounded MESE reaches exactly 0 or 1 only with infinite Lagrange
// multipliers, so signals are kept a hair inside: a change of at most 1e-5
// in reflectance, far below any visible difference.
constexpr double kSignalMargin = 1e-5;
double clamp01(double v) { return std::min(1.0 - kSignalMargin, std::max(kSignalMargin, v)); }

}  // namespace

double phase_of(double lambda) { return kPi * (lambda - kLambdaMin) / kLambdaRange - kPi; }
float phase_of(float lambda) {
  return static_cast<float>(kPi / kLambdaRange) * (lambda - static_cast<float>(kLambdaMin)) -
         static_cast<float>(kPi);
}

std::vector<double> trigonometric_moments(const SampledSpectrum& s, int count) {
  std::vector<double> phi, val;
  phi.push_back(-kPi);
  val.push_back(clamp01(s(kLambdaMin)));
  for (size_t i = 0; i < s.wavelengths().size(); ++i) {
    const double l = s.wavelengths()[i];
    if (l <= kLambdaMin || l >= kLambdaMax) continue;
    phi.push_back(phase_of(l));
    val.push_back(clamp01(s.values()[i]));
  }
  phi.push_back(0.0);
  val.push_back(clamp01(s(kLambdaMax)));
  return moments_of_knots(phi, val, count);
}

std::vector<double> trigonometric_moments(const GridSpectrum& g, int count) {
  std::vector<double> phi(kGridCount), val(kGridCount);
  for (int i = 0; i < kGridCount; ++i) {
    phi[i] = phase_of(grid_lambda(i));
    val[i] = clamp01(g[i]);
  }
  return moments_of_knots(phi, val, count);
}

HerglotzForm prepare_herglotz(const double* c_in, int count) {
  if (count < 1 || count > kMaxCoefficients)
    throw InvalidMoments("moment count " + std::to_string(count) + " outside 1.." +
                         std::to_string(kMaxCoefficients));
  const int m = count - 1;
  std::vector<double> c(c_in, c_in + count);
  for (double v : c)
    if (!std::isfinite(v)) throw InvalidMoments("moment vector has a non-finite entry");
  c[0] = std::clamp(c[0], 1e-7, 1.0 - 1e-7);
  HerglotzForm h;
  h.e.assign(count, cplx(0, 0));
  // Exponential moments (Peters et al. 2019, Eq. 9 recursion).
  h.e[0] = std::exp(cplx(0, kPi * (c[0] - 0.5))) / (4.0 * kPi);
  for (int l = 1; l <= m; ++l) {
    cplx sum(0, 0);
    for (int j = 0; j < l; ++j) sum += double(l - j) * c[l - j] * h.e[j];
    h.e[l] = cplx(0, 2.0 * kPi / l) * sum;
  }
  h.e[0] *= 2.0;
  // Levinson recursion on the Hermitian Toeplitz matrix with diagonal
  // Re(e_0) and sub-diagonals e_k: q = first column of its inverse.
  const double r0 = h.e[0].real();
  if (!(r0 > 0)) throw InvalidMoments("zeroth exponential moment is not positive");
  // With T_j q = (1, 0, ..., 0), extending q by a zero leaves the residual
  // `dot` in the last row; subtracting dot times the flipped conjugate
  // (whose residual is conj(dot) in the first row) and renormalising gives
  // the next column. |dot| < 1 at every step iff T is positive definite,
  // i.e. iff the moments belong to a signal in [0, 1].
  std::vector<cplx> q(count, cplx(0, 0)), prev;
  q[0] = 1.0 / r0;
  for (int j = 1; j <= m; ++j) {
    cplx dot = q[0].real() * h.e[j];
    for (int k = 1; k < j; ++k) dot += q[k] * h.e[j - k];
    const double one_minus = 1.0 - std::norm(dot);
    if (!(one_minus > 1e-14) || !std::isfinite(one_minus))
      throw InvalidMoments(
          "moments are not those of a signal in [0, 1] (Toeplitz matrix not positive definite)");
    prev = q;
    for (int k = 0; k <= j; ++k) {
      const cplx a = k < j ? prev[k] : cplx(0, 0);
      const cplx b = k > 0 ? std::conj(prev[j - k]) : cplx(0, 0);
      q[k] = (a - dot * b) / one_minus;
    }
  }
  for (cplx& v : q) v *= 2.0 * kPi;
  h.q = std::move(q);
  return h;
}

double evaluate_herglotz(const HerglotzForm& h, double phase) {
  const int m = static_cast<int>(h.e.size()) - 1;
  const cplx zbar = std::exp(cplx(0, -phase));
  // p_j = q_j + p_{j-1} z̄   (Horner on the reversed polynomial)
  std::vector<cplx> p(m + 1);
  p[0] = h.q[0];
  for (int j = 1; j <= m; ++j) p[j] = h.q[j] + p[j - 1] * zbar;
  cplx sum(0, 0);
  for (int j = 1; j <= m; ++j) sum += p[m - j] * h.e[j];
  const cplx herglotz = h.e[0] + 2.0 * sum / p[m];
  return std::atan2(herglotz.imag(), herglotz.real()) / kPi + 0.5;
}

std::vector<double> lagrange_multipliers(const HerglotzForm& h) {
  // tan(π (g(φ) - 1/2)) is a real cosine series of degree m; sample it at
  // N = 2m + 2 equispaced phases of the full circle (N > 2m: no alias folds
  // in) and take its cosine coefficients. Im/Re of the Herglotz transform
  // gives the tangent without the loss of precision of tan() near 0 or 1.
  const int m = static_cast<int>(h.e.size()) - 1;
  const int n = 2 * m + 2;
  std::vector<double> a(m + 1, 0.0);
  std::vector<cplx> p(m + 1);
  for (int k = 0; k < n; ++k) {
    const double phi = 2.0 * kPi * k / n - kPi;
    const cplx zbar(std::cos(phi), -std::sin(phi));
    p[0] = h.q[0];
    for (int j = 1; j <= m; ++j) p[j] = h.q[j] + p[j - 1] * zbar;
    cplx sum(0, 0);
    for (int j = 1; j <= m; ++j) sum += p[m - j] * h.e[j];
    const cplx hv = h.e[0] + 2.0 * sum / p[m];
    const double t = hv.imag() / hv.real();
    if (!std::isfinite(t) || !(hv.real() > 0))
      throw InvalidMoments("moments lie on the boundary of the moment space (signal at 0 or 1)");
    // Accumulate t cos(lφ) for all l with the Chebyshev recurrence.
    const double c1 = zbar.real();
    double c_prev = 1.0, c = c1;
    a[0] += t;
    for (int l = 1; l <= m; ++l) {
      a[l] += t * c;
      const double next = 2.0 * c1 * c - c_prev;
      c_prev = c;
      c = next;
    }
  }
  a[0] /= n;
  for (int l = 1; l <= m; ++l) a[l] *= 2.0 / n;
  return a;
}

std::vector<double> prepare_lagrange(const double* c, int count) {
  return lagrange_multipliers(prepare_herglotz(c, count));
}

double evaluate_lagrange(const double* a, int count, double phase) {
  return evaluate_lagrange_cos(a, count, std::cos(phase));
}

double evaluate_lagrange_cos(const double* a, int count, double x) {
  double b1 = 0, b2 = 0;
  for (int k = count - 1; k >= 1; --k) {
    const double b0 = a[k] + 2.0 * x * b1 - b2;
    b2 = b1;
    b1 = b0;
  }
  const double series = a[0] + x * b1 - b2;
  return std::atan(series) / kPi + 0.5;
}

float evaluate_lagrange(const float* a, int count, float phase) {
  float out[4];
  const float lambda = (phase + static_cast<float>(kPi)) * static_cast<float>(kLambdaRange / kPi) +
                       static_cast<float>(kLambdaMin);
  const float l4[4] = {lambda, lambda, lambda, lambda};
  evaluate_lagrange4(a, count, l4, out);
  return out[0];
}

GridSpectrum reconstruct_on_grid(const std::vector<double>& a) {
  static const GridSpectrum cos_grid = [] {
    GridSpectrum c;
    for (int i = 0; i < kGridCount; ++i) c[i] = std::cos(phase_of(grid_lambda(i)));
    return c;
  }();
  GridSpectrum g;
  for (int i = 0; i < kGridCount; ++i)
    g[i] = evaluate_lagrange_cos(a.data(), static_cast<int>(a.size()), cos_grid[i]);
  return g;
}

CoefficientChoice choose_coefficient_count(const GridSpectrum& g, double max_de, int first,
                                           int last) {
  static const Colorimeter fl11(illuminant("FL11"));
  GridSpectrum clamped;
  for (int i = 0; i < kGridCount; ++i) clamped[i] = clamp01(g[i]);
  const Vec3 lab = xyz_to_lab(fl11.xyz(clamped), fl11.white());
  CoefficientChoice best;
  for (int n = first; n <= last; ++n) {
    std::vector<double> c = trigonometric_moments(clamped, n);
    const GridSpectrum r = reconstruct_on_grid(prepare_lagrange(c.data(), n));
    const double de = ciede2000(lab, xyz_to_lab(fl11.xyz(r), fl11.white()));
    best = {n, de, de <= max_de, std::move(c)};
    if (de <= max_de) return best;
  }
  return best;
}

}  // namespace prism
