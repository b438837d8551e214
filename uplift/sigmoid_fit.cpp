#include "uplift/sigmoid_fit.h"

#include <ceres/tiny_solver.h>
#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "common/error.h"
#include "uplift/gamut.h"
#include "uplift/lattice.h"

namespace prism {
namespace {

constexpr double kEps = 216.0 / 24389.0, kKappa = 24389.0 / 27.0;

double lab_f(double t) { return t > kEps ? std::cbrt(t) : (kKappa * t + 16.0) / 116.0; }
double lab_df(double t) {
  return t > kEps ? 1.0 / (3.0 * std::cbrt(t * t)) : kKappa / 116.0;
}

// Residuals: Lab(current) - Lab(target), with the Jacobian by the chain rule
// through XYZ (all under the fitting illuminant, white = its perfect white).
struct LabCost {
  typedef double Scalar;
  enum { NUM_RESIDUALS = 3, NUM_PARAMETERS = 3 };

  const std::array<GridSpectrum, 3>* w;  // reflectance -> XYZ weights
  const std::array<double, kGridCount>* t;
  Vec3 white, target_lab;

  bool operator()(const double* c, double* residual, double* jacobian) const {
    double xyz[3] = {0, 0, 0};
    double dxyz[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // [xyz][coeff]
    for (int i = 0; i < kGridCount; ++i) {
      const double ti = (*t)[i];
      const double x = (c[0] * ti + c[1]) * ti + c[2];
      const double r2 = 1.0 / (1.0 + x * x), r = std::sqrt(r2);
      const double s = 0.5 + 0.5 * x * r;
      const double ds = 0.5 * r * r2;  // dσ/dx
      const double basis[3] = {ti * ti, ti, 1.0};
      for (int k = 0; k < 3; ++k) {
        const double wk = (*w)[k][i];
        xyz[k] += wk * s;
        const double g = wk * ds;
        for (int p = 0; p < 3; ++p) dxyz[k][p] += g * basis[p];
      }
    }
    const double u[3] = {xyz[0] / white[0], xyz[1] / white[1], xyz[2] / white[2]};
    const double f[3] = {lab_f(u[0]), lab_f(u[1]), lab_f(u[2])};
    residual[0] = 116.0 * f[1] - 16.0 - target_lab[0];
    residual[1] = 500.0 * (f[0] - f[1]) - target_lab[1];
    residual[2] = 200.0 * (f[1] - f[2]) - target_lab[2];
    if (jacobian) {
      const double df[3] = {lab_df(u[0]) / white[0], lab_df(u[1]) / white[1], lab_df(u[2]) / white[2]};
      for (int p = 0; p < 3; ++p) {
        const double gx = df[0] * dxyz[0][p], gy = df[1] * dxyz[1][p], gz = df[2] * dxyz[2][p];
        // Column-major 3x3: jacobian[row + 3 * column].
        jacobian[0 + 3 * p] = 116.0 * gy;
        jacobian[1 + 3 * p] = 500.0 * (gx - gy);
        jacobian[2 + 3 * p] = 200.0 * (gy - gz);
      }
    }
    return true;
  }
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

SigmoidPointFitter::SigmoidPointFitter(const RgbSpace& space, const Illuminant& il, const Observer& obs)
    : to_rgb_(space, il, obs) {
  for (int i = 0; i < kGridCount; ++i) t_[i] = normalised_lambda(grid_lambda(i));
}

Vec3 SigmoidPointFitter::rgb_of(const double c[3]) const {
  GridSpectrum s;
  for (int i = 0; i < kGridCount; ++i) s[i] = sigmoid((c[0] * t_[i] + c[1]) * t_[i] + c[2]);
  return to_rgb_.rgb(s);
}

double SigmoidPointFitter::delta_e(const Vec3& rgb, const double c[3]) const {
  const Vec3& white = to_rgb_.colorimeter().white();
  return ciede2000(xyz_to_lab(to_rgb_.rgb_to_xyz(rgb), white),
                   xyz_to_lab(to_rgb_.rgb_to_xyz(rgb_of(c)), white));
}

double SigmoidPointFitter::fit(const Vec3& rgb, double c[3]) const {
  if (rgb[0] == rgb[1] && rgb[1] == rgb[2]) {
    c[0] = c[1] = 0;
    c[2] = sigmoid_inverse(rgb[0]);
    return 0;
  }
  LabCost cost;
  cost.w = &to_rgb_.colorimeter().weights();
  cost.t = &t_;
  cost.white = to_rgb_.colorimeter().white();
  cost.target_lab = xyz_to_lab(to_rgb_.rgb_to_xyz(rgb), cost.white);
  ceres::TinySolver<LabCost> solver;
  solver.options.max_num_iterations = 50;
  solver.options.gradient_tolerance = 1e-12;
  solver.options.parameter_tolerance = 1e-12;
  solver.options.cost_threshold = 1e-14;
  Eigen::Vector3d x(c[0], c[1], c[2]);
  solver.Solve(cost, &x);
  if (!x.allFinite()) x = Eigen::Vector3d(0, 0, sigmoid_inverse((rgb[0] + rgb[1] + rgb[2]) / 3));
  for (int k = 0; k < 3; ++k) c[k] = x[k];
  return delta_e(rgb, c);
}

SigmoidCube fit_sigmoid_cube(const SigmoidFitOptions& opt, SigmoidFitStats* stats,
                             const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  const RgbSpace& space = rgb_space(opt.space);
  const Illuminant il = illuminant(opt.illuminant.empty() ? space.white_name : opt.illuminant);
  const Observer obs = opt.observer.empty() ? cie1931() : observer(opt.observer);
  if (obs.camera) throw Error("--observer " + opt.observer + ": a fit needs an observer (columns x,y,z); a camera has no CIELAB");
  const SigmoidPointFitter fitter(space, il, obs);
  const ReflectanceGamut gamut(space, il, obs);
  const Lattice lattice{opt.res};
  const int depth = ReflectanceGamut::depth_for_resolution(opt.res);
  const Propagation prop = propagate_from(lattice, lattice.centre_points());

  std::vector<double> coeff(3 * lattice.size(), 0.0);
  std::vector<double> de(lattice.size(), 0.0);
  std::vector<char> mapped(lattice.size(), 0);
  std::atomic<size_t> done{0};
  for (const std::vector<size_t>& layer : prop.layers) {
    tbb::parallel_for(size_t(0), layer.size(), [&](size_t n) {
      const size_t idx = layer[n];
      Vec3 target = lattice.rgb(idx);
      if (!gamut.contains(target)) {
        target = gamut.map_into(target, depth);
        mapped[idx] = 1;
      }
      double c[3] = {0, 0, sigmoid_inverse((target[0] + target[1] + target[2]) / 3)};
      const std::vector<size_t> priors = prop.priors(lattice, idx);
      if (!priors.empty()) {
        c[2] = 0;
        for (size_t p : priors)
          for (int k = 0; k < 3; ++k) c[k] += coeff[3 * p + k] / priors.size();
      }
      de[idx] = fitter.fit(target, c);
      for (int k = 0; k < 3; ++k) coeff[3 * idx + k] = c[k];
      const size_t d = done.fetch_add(1) + 1;
      if (progress && (d % 4096 == 0 || d == lattice.size())) progress(d, lattice.size());
    });
  }

  CubeHeader h;
  h.model = CubeModel::Sigmoid;
  h.space = opt.space;
  h.res = opt.res;
  h.illuminant = il.name;
  h.settings = "solver=ceres::TinySolver;residual=CIELAB;jacobian=analytic;propagation=centre-out;"
               "gamut=node-clip-depth-" + std::to_string(depth) + (obs.name != "cie1931-2" ? ";observer=" + obs.name : "");
  std::vector<float> cf(coeff.begin(), coeff.end());
  if (stats) {
    stats->points = lattice.size();
    stats->gamut_mapped = 0;
    stats->worst_delta_e = 0;
    for (size_t i = 0; i < lattice.size(); ++i) {
      stats->gamut_mapped += mapped[i];
      if (!mapped[i]) stats->worst_delta_e = std::max(stats->worst_delta_e, de[i]);
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->cpu_seconds = cpu_seconds() - cpu0;
  }
  return SigmoidCube(std::move(h), std::move(cf));
}

}  // namespace prism
