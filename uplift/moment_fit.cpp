#include "uplift/moment_fit.h"

#include <ceres/tiny_solver.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "uplift/constraint_moments.h"
#include "uplift/error.h"
#include "uplift/gamut.h"
#include "uplift/lattice.h"
#include "uplift/moments.h"
#include "uplift/sigmoid_fit.h"

namespace prism {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Reconstructs a moment vector on the 1 nm grid; false for invalid moments.
bool reconstruct(const double* c, int n, GridSpectrum& out, std::vector<double>* lagrange = nullptr) {
  try {
    std::vector<double> a = prepare_lagrange(c, n);
    out = reconstruct_on_grid(a);
    if (lagrange) *lagrange = std::move(a);
    return true;
  } catch (const InvalidMoments&) {
    return false;
  }
}

// Where and how a fit samples the reconstructed spectrum: cos φ of each
// sample and the weights taking the samples to XYZ under the fitting
// illuminant. The fine set is the 1 nm grid itself; the coarse set takes
// every 5th grid wavelength with hat-function weights (exact for spectra
// that are linear between them), 5x cheaper, for the bulk of the iterations.
struct SampleSet {
  std::vector<double> cos_phase;
  std::vector<double> w[3];
  std::vector<int> grid_index;  // grid sample each sample sits on

  static SampleSet fine(const Colorimeter& cm) {
    SampleSet s;
    for (int i = 0; i < kGridCount; ++i) {
      s.cos_phase.push_back(std::cos(phase_of(grid_lambda(i))));
      for (int k = 0; k < 3; ++k) s.w[k].push_back(cm.weights()[k][i]);
      s.grid_index.push_back(i);
    }
    return s;
  }
  static SampleSet coarse(const Colorimeter& cm, int step) {
    SampleSet s;
    for (int i = 0; i < kGridCount; i += step) {
      s.cos_phase.push_back(std::cos(phase_of(grid_lambda(i))));
      s.grid_index.push_back(i);
    }
    const int n = static_cast<int>(s.grid_index.size());
    for (int k = 0; k < 3; ++k) s.w[k].assign(n, 0.0);
    for (int i = 0; i < kGridCount; ++i) {
      const int j = std::min(i / step, n - 2);
      const double t = double(i - s.grid_index[j]) / double(s.grid_index[j + 1] - s.grid_index[j]);
      for (int k = 0; k < 3; ++k) {
        s.w[k][j] += (1 - t) * cm.weights()[k][i];
        s.w[k][j + 1] += t * cm.weights()[k][i];
      }
    }
    return s;
  }
};

// Residuals for one lattice point: CIELAB difference to the target under the
// fitting illuminant (3), plus optionally the distance to the spectrum the
// point aims at (Eq. 3's distance residual, as an RMS over the samples
// instead of the paper's sum of absolute values, so that it is smooth).
// Central differences give the Jacobian: preparation has no closed-form
// derivative.
struct MomentCost {
  typedef double Scalar;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = Eigen::Dynamic };
  const SampleSet* samples;
  Vec3 white, target_lab;
  const GridSpectrum* constraint = nullptr;
  double distance_weight = 0;
  int n = 3;

  int NumResiduals() const { return constraint ? 4 : 3; }
  int NumParameters() const { return n; }

  bool residuals(const double* c, double* r) const {
    std::vector<double> a;
    try {
      a = prepare_lagrange(c, n);
    } catch (const InvalidMoments&) {
      return false;
    }
    double xyz[3] = {0, 0, 0}, dist = 0;
    const size_t m = samples->cos_phase.size();
    for (size_t j = 0; j < m; ++j) {
      const double g = evaluate_lagrange_cos(a.data(), n, samples->cos_phase[j]);
      for (int k = 0; k < 3; ++k) xyz[k] += samples->w[k][j] * g;
      if (constraint) {
        const double d = g - (*constraint)[samples->grid_index[j]];
        dist += d * d;
      }
    }
    const Vec3 lab = xyz_to_lab({xyz[0], xyz[1], xyz[2]}, white);
    for (int k = 0; k < 3; ++k) r[k] = lab[k] - target_lab[k];
    if (constraint) r[3] = distance_weight * std::sqrt(dist / m);
    return true;
  }

  // Moments outside the valid region get a huge constant cost, so
  // Levenberg-Marquardt rejects the step and shrinks its trust region
  // instead of aborting.
  bool operator()(const double* c, double* r, double* jacobian) const {
    if (!residuals(c, r)) {
      for (int k = 0; k < NumResiduals(); ++k) r[k] = 1e6;
      if (jacobian) std::fill(jacobian, jacobian + NumResiduals() * n, 0.0);
      return true;
    }
    if (!jacobian) return true;
    const int m = NumResiduals();
    std::vector<double> x(c, c + n), rp(m), rm(m);
    for (int p = 0; p < n; ++p) {
      const double h = 1e-6 * std::max(1.0, std::abs(c[p]));
      x[p] = c[p] + h;
      const bool okp = residuals(x.data(), rp.data());
      x[p] = c[p] - h;
      const bool okm = residuals(x.data(), rm.data());
      x[p] = c[p];
      for (int k = 0; k < m; ++k) {
        if (okp && okm) jacobian[k + m * p] = (rp[k] - rm[k]) / (2 * h);
        else if (okp) jacobian[k + m * p] = (rp[k] - r[k]) / h;
        else if (okm) jacobian[k + m * p] = (r[k] - rm[k]) / h;
        else jacobian[k + m * p] = 0;
      }
    }
    return true;
  }
};

struct Fitted {
  std::vector<double> moments, lagrange;
  double delta_e = 1e9;
  bool ok = false;
};

struct FitContext {
  const SpectrumToRgb* to_rgb;
  SampleSet fine, coarse;
  explicit FitContext(const SpectrumToRgb& t)
      : to_rgb(&t), fine(SampleSet::fine(t.colorimeter())), coarse(SampleSet::coarse(t.colorimeter(), 5)) {}
};

Fitted fit_point(const FitContext& ctx, const Vec3& target_rgb, std::vector<double> start,
                 const GridSpectrum* constraint, int iterations) {
  const SpectrumToRgb& to_rgb = *ctx.to_rgb;
  MomentCost cost;
  const Vec3& white = to_rgb.colorimeter().white();
  cost.white = white;
  cost.target_lab = xyz_to_lab(to_rgb.rgb_to_xyz(target_rgb), white);
  cost.constraint = constraint;
  cost.distance_weight = 30.0;
  cost.n = static_cast<int>(start.size());
  ceres::TinySolver<MomentCost> solver;
  solver.options.gradient_tolerance = 1e-10;
  solver.options.parameter_tolerance = 1e-10;
  solver.options.cost_threshold = 1e-12;
  Eigen::VectorXd x = Eigen::Map<Eigen::VectorXd>(start.data(), cost.n);
  // Most iterations on the coarse samples, then a polish on the 1 nm grid.
  cost.samples = &ctx.coarse;
  solver.options.max_num_iterations = iterations;
  solver.Solve(cost, &x);
  cost.samples = &ctx.fine;
  solver.options.max_num_iterations = constraint ? 2 * iterations : 6;
  solver.Solve(cost, &x);
  Fitted f;
  f.moments.assign(x.data(), x.data() + cost.n);
  GridSpectrum s;
  if (!x.allFinite() || !reconstruct(f.moments.data(), cost.n, s, &f.lagrange)) return f;
  f.delta_e = ciede2000(cost.target_lab, xyz_to_lab(to_rgb.colorimeter().xyz(s), white));
  f.ok = true;
  return f;
}

// A flat 3-moment representation of the target's mean: the last resort that
// keeps every stored representation valid.
Fitted flat_fallback(const Vec3& tgt) {
  Fitted f;
  f.moments = {std::clamp((tgt[0] + tgt[1] + tgt[2]) / 3, 0.0, 1.0), 0.0, 0.0};
  f.lagrange = prepare_lagrange(f.moments.data(), 3);
  f.ok = true;
  return f;
}

// B = Wᵀ (W Wᵀ)⁻¹: column k is the smallest spectrum (L2 on the grid) with
// RGB e_k. (A variant weighted by s (1 - s), which keeps offsets away from
// 0 and 1, measured worse on the ColorChecker: 0.061 vs 0.058 mean ΔE00.)
std::array<GridSpectrum, 3> least_norm_basis(const SpectrumToRgb& to_rgb) {
  const auto& w = to_rgb.weights();
  Mat3 g{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < kGridCount; ++i) g[a][b] += w[a][i] * w[b][i];
  const Mat3 gi = inverse(g);
  std::array<GridSpectrum, 3> basis{};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < kGridCount; ++i)
      basis[k][i] = w[0][i] * gi[0][k] + w[1][i] * gi[1][k] + w[2][i] * gi[2][k];
  return basis;
}

// Equal-part average of all representations of a fitted point (Sec. 3.4).
GridSpectrum averaged_spectrum(const std::vector<Fitted>& reps) {
  GridSpectrum acc{};
  for (const Fitted& f : reps) {
    const GridSpectrum s = reconstruct_on_grid(f.lagrange);
    for (int i = 0; i < kGridCount; ++i) acc[i] += s[i] / reps.size();
  }
  return acc;
}

}  // namespace

std::string MomentFitReport::summary() const {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "lattice points " << points << "; constraints seeded " << seeded_constraints << " ("
    << seeded_corners << " corner fits, " << failed_corners << " fell back to 3 coefficients); "
    << insufficient_moments << " constraints did not reach the max ΔE within the coefficient limit\n";
  for (const auto& c : collisions) o << "  not seeded (collision): " << c << "\n";
  for (const auto& c : outside) o << "  not seeded (outside the cube): " << c << "\n";
  o << "filled " << filled_points << " points (" << fill_more_moments << " needed 4-8 moments), gamut-mapped "
    << gamut_mapped << ", worst fill ΔE00 " << worst_fill_delta_e << " (" << fill_above_0_1 << " above 0.1)\n";
  o << "time: seeding " << seconds_seeding << " s, fitting " << seconds_fitting << " s, gamut mapping "
    << seconds_gamut << " s, total " << seconds_total << " s\n";
  return o.str();
}

MomentCube fit_moment_cube(const MomentFitOptions& opt, MomentFitReport* report_out,
                           const MomentProgressFn& progress) {
  if (opt.max_coefficients < 4 || opt.max_coefficients > kMaxCoefficients)
    throw Error("--max-coefficients: " + std::to_string(opt.max_coefficients) + " outside 4.." +
                std::to_string(kMaxCoefficients));
  const auto t_start = Clock::now();
  MomentFitReport rep;
  const RgbSpace& space = rgb_space(opt.space);
  const Illuminant il = illuminant(opt.illuminant.empty() ? space.white_name : opt.illuminant);
  const SpectrumToRgb to_rgb(space, il);
  const SigmoidPointFitter sigmoid_fitter(space, il);
  const FitContext ctx(to_rgb);
  const Lattice lattice{opt.res};
  const int res = opt.res;
  rep.points = lattice.size();

  // Gamut: which lattice points are realisable, and where the others map.
  auto t = Clock::now();
  const ReflectanceGamut gamut(space, il);
  const int depth = ReflectanceGamut::depth_for_resolution(res);
  std::vector<Vec3> target(lattice.size());
  std::vector<char> mapped(lattice.size(), 0);
  tbb::parallel_for(size_t(0), lattice.size(), [&](size_t i) {
    const Vec3 rgb = lattice.rgb(i);
    if (gamut.contains(rgb)) {
      target[i] = rgb;
    } else {
      target[i] = gamut.map_into(rgb, depth);
      mapped[i] = 1;
    }
  });
  for (char m : mapped) rep.gamut_mapped += m;
  rep.seconds_gamut = since(t);

  // Seeding: moments and voxel of every constraint.
  t = Clock::now();
  const size_t k = opt.constraints.names.size();
  std::vector<GridSpectrum> spectra(k);
  std::vector<ConstraintMoments> choice(k);
  std::vector<Vec3> rgb(k);
  tbb::parallel_for(size_t(0), k, [&](size_t c) {
    spectra[c] = opt.constraints.spectrum(c).on_grid();
    for (double& v : spectra[c]) v = std::clamp(v, 0.0, 1.0);
    ConstraintMomentOptions co;
    co.max_delta_e = opt.max_delta_e;
    co.max_sample_error = opt.max_sample_error;
    co.last = opt.max_coefficients;
    choice[c] = represent_constraint(spectra[c], co);
    rgb[c] = to_rgb.rgb(spectra[c]);
  });
  std::vector<ConstraintStatus> status(k, ConstraintStatus::Seeded);
  std::map<size_t, size_t> voxel_owner;  // voxel lower corner -> constraint
  std::vector<size_t> voxel_of(k, 0);
  for (size_t c = 0; c < k; ++c) {
    const std::string& name = opt.constraints.names[c];
    const Vec3& v = rgb[c];
    const double tol = 1e-9;
    if (v[0] < -tol || v[1] < -tol || v[2] < -tol || v[0] > 1 + tol || v[1] > 1 + tol || v[2] > 1 + tol) {
      status[c] = ConstraintStatus::OutsideCube;
      char buf[160];
      std::snprintf(buf, sizeof buf, " (RGB %.4f %.4f %.4f)", v[0], v[1], v[2]);
      rep.outside.push_back(name + buf);
      continue;
    }
    const float f[3] = {float(v[0]), float(v[1]), float(v[2])};
    const VoxelPosition p = locate(res, f);
    const size_t voxel = lattice.index(p.i[0], p.i[1], p.i[2]);
    auto [it, inserted] = voxel_owner.emplace(voxel, c);
    if (!inserted) {
      status[c] = ConstraintStatus::Collision;
      rep.collisions.push_back(name + " (shares its voxel with " + opt.constraints.names[it->second] + ")");
      continue;
    }
    voxel_of[c] = voxel;
    if (!choice[c].sufficient) ++rep.insufficient_moments;
    ++rep.seeded_constraints;
  }

  // Seeded corner fits: all 8 corners of each seeded voxel, in parallel.
  struct CornerJob {
    size_t constraint, point;
  };
  std::vector<CornerJob> jobs;
  for (const auto& [voxel, c] : voxel_owner) {
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          jobs.push_back({c, voxel + dx + size_t(dy) * res + size_t(dz) * res * res});
  }
  std::vector<Fitted> corner_fit(jobs.size());
  std::atomic<size_t> done{0};
  const size_t total_work = jobs.size() + lattice.size();
  std::atomic<size_t> failed{0};
  // The spectrum each corner aims at: the constraint plus the smallest
  // spectral offset that moves its RGB to the corner's, s + B (corner - rgb)
  // (least_norm_basis). B is linear and the same for the 8 corners, so the
  // trilinear blend of the 8 aims at the constraint's RGB is the constraint
  // itself: interpolation returns the seed, and the distance residual no
  // longer fights the colour residuals.
  const std::array<GridSpectrum, 3> offset_basis = least_norm_basis(to_rgb);
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t j) {
    const CornerJob& job = jobs[j];
    const size_t c = job.constraint;
    const Vec3 delta = {target[job.point][0] - rgb[c][0], target[job.point][1] - rgb[c][1],
                    target[job.point][2] - rgb[c][2]};
    GridSpectrum aim;
    for (int i = 0; i < kGridCount; ++i)
      aim[i] = std::clamp(spectra[c][i] + delta[0] * offset_basis[0][i] + delta[1] * offset_basis[1][i] +
                              delta[2] * offset_basis[2][i], 0.0, 1.0);
    const int n = choice[c].count;
    Fitted f = fit_point(ctx, target[job.point], trigonometric_moments(aim, n), &aim, 8);
    if (!f.ok || f.delta_e > 0.5) {
      // The paper's fallback: store the corner with 3 coefficients, from the
      // constraint's spectrum recalculated, colour residuals only.
      ++failed;
      f = fit_point(ctx, target[job.point], trigonometric_moments(spectra[job.constraint], 3), nullptr, 50);
      if (!f.ok) f = flat_fallback(target[job.point]);
    }
    corner_fit[j] = std::move(f);
    const size_t d = ++done;
    if (progress && d % 64 == 0) progress(d, total_work);
  });
  rep.seeded_corners = jobs.size();
  rep.failed_corners = failed;
  rep.seconds_seeding = since(t);

  // Per lattice point: its representations, with constraint ids.
  t = Clock::now();
  std::vector<std::vector<Fitted>> reps(lattice.size());
  std::vector<std::vector<int32_t>> ids(lattice.size());
  std::vector<size_t> seeds;
  for (size_t j = 0; j < jobs.size(); ++j) {
    const size_t p = jobs[j].point;
    if (reps[p].empty()) seeds.push_back(p);
    reps[p].push_back(corner_fit[j]);
    ids[p].push_back(static_cast<int32_t>(jobs[j].constraint));
  }
  const bool unconstrained = seeds.empty();
  if (unconstrained) seeds = lattice.centre_points();
  const Propagation prop = propagate_from(lattice, seeds);
  std::vector<double> fill_de(lattice.size(), 0.0);
  for (size_t layer = 0; layer < prop.layers.size(); ++layer) {
    const std::vector<size_t>& points = prop.layers[layer];
    tbb::parallel_for(size_t(0), points.size(), [&](size_t n) {
      const size_t idx = points[n];
      if (!reps[idx].empty()) return;  // seeded
      const Vec3& tgt = target[idx];
      Fitted f;
      if (tgt[0] == tgt[1] && tgt[1] == tgt[2]) {
        // Greys are exactly flat: c = (v, 0, 0).
        f.moments = {tgt[0], 0.0, 0.0};
        f.lagrange = prepare_lagrange(f.moments.data(), 3);
        f.ok = true;
        f.delta_e = 0;
      } else {
        // Coefficient recalculation (Sec. 3.3.1): the priors' spectra,
        // each the equal-part average of its representations, averaged and
        // stored with 3 moments.
        GridSpectrum prior{};
        const std::vector<size_t> pri = prop.priors(lattice, idx);
        if (pri.empty()) {
          prior.fill((tgt[0] + tgt[1] + tgt[2]) / 3);
        } else {
          for (size_t q : pri) {
            const GridSpectrum s = averaged_spectrum(reps[q]);
            for (int i = 0; i < kGridCount; ++i) prior[i] += s[i] / pri.size();
          }
        }
        f = fit_point(ctx, tgt, trigonometric_moments(prior, 3), nullptr, 50);
        if (!f.ok || f.delta_e > 0.01) {
          // Far from the seeds a neighbour's prior can lead LM astray for
          // saturated colours: restart from the 3 moments of the sigmoid
          // spectrum fitted to the same RGB (always smooth and close).
          double c[3] = {0, 0, sigmoid_inverse((tgt[0] + tgt[1] + tgt[2]) / 3)};
          sigmoid_fitter.fit(tgt, c);
          GridSpectrum sig;
          for (int i = 0; i < kGridCount; ++i) sig[i] = evaluate_sigmoid(c, grid_lambda(i));
          Fitted g = fit_point(ctx, tgt, trigonometric_moments(sig, 3), nullptr, 50);
          if (g.ok && (!f.ok || g.delta_e < f.delta_e)) f = std::move(g);
          if (f.ok && f.delta_e > 0.01) {
            // Near the object-colour boundary (wide gamut) three moments
            // cannot reach some colours at all: grow |c| up to 8, colour
            // residuals only, from the best spectrum so far and the sigmoid's.
            for (int n = 4; n <= 8 && f.delta_e > 0.01; ++n) {
              for (const GridSpectrum& start : {reconstruct_on_grid(f.lagrange), sig}) {
                Fitted h = fit_point(ctx, tgt, trigonometric_moments(start, n), nullptr, 50);
                if (h.ok && h.delta_e < f.delta_e) f = std::move(h);
              }
            }
          }
        }
        if (!f.ok) {
          GridSpectrum flat;
          flat.fill(std::clamp((tgt[0] + tgt[1] + tgt[2]) / 3, 0.0, 1.0));
          f = fit_point(ctx, tgt, trigonometric_moments(flat, 3), nullptr, 50);
        }
        if (!f.ok) f = flat_fallback(tgt);
      }
      fill_de[idx] = f.delta_e;  // against the (mapped) target
      reps[idx].push_back(std::move(f));
      ids[idx].push_back(kNoConstraint);
      const size_t d = ++done;
      if (progress && d % 256 == 0) progress(d, total_work);
    });
  }
  for (size_t i = 0; i < lattice.size(); ++i) {
    if (ids[i].size() == 1 && ids[i][0] == kNoConstraint) {
      ++rep.filled_points;
      rep.worst_fill_delta_e = std::max(rep.worst_fill_delta_e, fill_de[i]);
      rep.fill_above_0_1 += fill_de[i] > 0.1;
      rep.fill_more_moments += reps[i][0].moments.size() > 3;
    }
  }
  rep.seconds_fitting = since(t);
  if (progress) progress(total_work, total_work);

  CubeHeader h;
  h.model = CubeModel::Moment;
  h.space = opt.space;
  h.res = res;
  h.max_delta_e = opt.max_delta_e;
  h.illuminant = il.name;
  h.settings = "constraints=" + opt.constraints_source +
               ";max_coefficients=" + std::to_string(opt.max_coefficients) +
               ";max_sample_error=" + std::to_string(opt.max_sample_error) + ";solver=ceres::TinySolver;residual=CIELAB+RMS-distance;"
               "fill=3-moments;gamut=node-clip-depth-" + std::to_string(depth) +
               (unconstrained ? ";unconstrained" : "");
  MomentCube::Builder b(h, opt.constraints.names, status);
  for (size_t i = 0; i < lattice.size(); ++i) {
    for (size_t r = 0; r < reps[i].size(); ++r) b.add(ids[i][r], reps[i][r].moments, reps[i][r].lagrange);
    b.end_point();
  }
  for (size_t c = 0; c < k; ++c) {
    if (status[c] != ConstraintStatus::Seeded) continue;
    const float f[3] = {float(rgb[c][0]), float(rgb[c][1]), float(rgb[c][2])};
    b.add_seed(c, f, choice[c].moments, choice[c].lagrange);
  }
  rep.seconds_total = since(t_start);
  if (report_out) *report_out = rep;
  return b.finish();
}

}  // namespace prism
