#include "uplift/moment_fit.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <map>
#include <sstream>

#include "uplift/cell_tree.h"
#include "uplift/colorimetry.h"
#include "uplift/constraint_moments.h"
#include "common/error.h"
#include "uplift/gamut.h"
#include "uplift/lattice.h"
#include "uplift/moment_point_fit.h"
#include "uplift/moments.h"
#include "uplift/sigmoid_fit.h"

namespace prism {

using namespace moment_fit_detail;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

const char* fill_name(FillMethod f) { return f == FillMethod::Learned ? "learned" : "recalc"; }

std::string MomentFitReport::summary() const {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "lattice points " << points << "; constraints seeded " << seeded_constraints << " ("
    << seeded_corners << " corner fits, " << polished_corners << " polished for colour, " << failed_corners
    << " fell back to 3 coefficients, worst corner ΔE00 " << worst_corner_delta_e << "); "
    << insufficient_moments << " constraints did not reach the max ΔE within the coefficient limit\n";
  for (const auto& c : collisions) o << "  not seeded (collision): " << c << "\n";
  for (const auto& c : outside) o << "  not seeded (outside the cube): " << c << "\n";
  for (const auto& c : metamers) o << "  not seeded (metamer): " << c << "\n";
  if (refined_voxels > 0) {
    o << "refined " << refined_voxels << " voxels: " << fine_points << " fine points (" << hanging_points
      << " hanging, " << filled_fine_points << " filled); cells per depth";
    for (size_t d = 0; d < cells_per_depth.size(); ++d) o << " " << d << ":" << cells_per_depth[d];
    o << "\n";
  }
  o << "filled " << filled_points << " points (" << fill_more_moments << " needed 4-8 moments), gamut-mapped "
    << gamut_mapped << ", worst fill ΔE00 " << worst_fill_delta_e << " (" << fill_above_0_1 << " above 0.1)\n";
  if (learned_points + learned_fallbacks + learned_far_points > 0)
    o << "learned fill: " << learned_points << " points took the learned spectrum, "
      << (learned_directions > 0 ? std::to_string(learned_far_points) +
                                       " far ones the recalculation's in the learned basis (" +
                                       std::to_string(learned_directions) + " learned directions), "
                                 : std::string())
      << learned_fallbacks << " fell back to the recalculation; k = " << learned_neighbours << ", bandwidth " << learned_bandwidth
      << (std::isnan(learned_loo_de) ? std::string(" (fixed)")
                                      : " (leave-one-out: mean ΔE00 " + std::to_string(learned_loo_de) +
                                            ", k = 8 / 0.5: " + std::to_string(learned_loo_de_fixed) + ")")
      << "\n";
  if (!std::isnan(learned_loo_recalc_de) && learned_loo_recalc_de > 0)
    o << "learned fill: reach " << learned_reach << " chosen by leave-one-out (mean ΔE00 " << learned_loo_reach_de
      << "; reach 0, the recalculation: " << learned_loo_recalc_de << ")"
      << (learned_reach <= 0 ? ": declined, the cube is the recalculation's" : "") << "\n";
  o << "time: seeding " << seconds_seeding << " s, fitting " << seconds_fitting << " s, gamut mapping "
    << seconds_gamut << " s, total " << seconds_total << " s\n";
  return o.str();
}

MomentCube fit_moment_cube(const MomentFitOptions& opt, MomentFitReport* report_out,
                           const MomentProgressFn& progress) {
  if (opt.max_coefficients < 4 || opt.max_coefficients > kMaxCoefficients)
    throw Error("--max-coefficients: " + std::to_string(opt.max_coefficients) + " outside 4.." +
                std::to_string(kMaxCoefficients));
  if (opt.learned_moments != 0 && (opt.learned_moments < 3 || opt.learned_moments > kMaxCoefficients))
    throw Error("--learned-moments: " + std::to_string(opt.learned_moments) + " (0: the learned basis, or 3.." +
                std::to_string(kMaxCoefficients) + ")");
  const auto t_start = Clock::now();
  MomentFitReport rep;
  const RgbSpace& space = rgb_space(opt.space);
  const Illuminant il = illuminant(opt.illuminant.empty() ? space.white_name : opt.illuminant);
  const Observer obs = opt.observer.empty() ? cie1931() : observer(opt.observer);
  if (obs.camera)
    throw Error("--observer " + opt.observer + ": a fit needs an observer (columns x,y,z); a camera has no CIELAB");
  const SpectrumToRgb to_rgb(space, il, obs);
  const SigmoidPointFitter sigmoid_fitter(space, il, obs);
  const FitContext ctx(to_rgb);
  const Lattice lattice{opt.res};
  const int res = opt.res;
  rep.points = lattice.size();

  // Gamut: which lattice points are realisable, and where the others map.
  auto t = Clock::now();
  const ReflectanceGamut gamut(space, il, obs);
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
  // Which constraints are seeded: outside the cube, metamers of a kept one,
  // (uniform) sharing a voxel with a kept one. Kept ones first: those named
  // in opt.keep, then file order.
  std::vector<ConstraintStatus> status(k, ConstraintStatus::Seeded);
  std::vector<int32_t> metamer_of(k, -1);
  std::vector<size_t> order;
  for (const std::string& name : opt.keep)
    if (std::find(opt.constraints.names.begin(), opt.constraints.names.end(), name) == opt.constraints.names.end())
      throw Error("--keep: no constraint named '" + name + "' in " + opt.constraints_source);
  for (int pass = 0; pass < 2; ++pass)
    for (size_t c = 0; c < k; ++c) {
      const bool named = std::find(opt.keep.begin(), opt.keep.end(), opt.constraints.names[c]) != opt.keep.end();
      if (named == (pass == 0)) order.push_back(c);
    }
  std::vector<std::array<float, 3>> frgb(k);
  for (size_t c = 0; c < k; ++c)
    for (int a = 0; a < 3; ++a) frgb[c][a] = float(rgb[c][a]);
  const bool adaptive = opt.structure == CubeStructure::Adaptive;
  const double tol = opt.metamer_tolerance;
  // The octree depth at which cells are no wider than the tolerance: any two
  // constraints further apart than it then own different cells.
  const int max_depth = std::clamp(int(std::ceil(std::log2(1.0 / ((res - 1) * std::max(tol, 1e-9))))) + 1, 1, kMaxTreeDepth);
  std::map<size_t, std::vector<size_t>> in_voxel;  // top voxel -> kept constraints, in priority order
  std::vector<size_t> kept;
  auto make_metamer = [&](size_t c, size_t of) {
    status[c] = ConstraintStatus::Metamer;
    metamer_of[c] = static_cast<int32_t>(of);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", tol);
    rep.metamers.push_back(opt.constraints.names[c] + " (metamer of " + opt.constraints.names[of] +
                           ": RGB within " + buf + ")");
  };
  for (size_t c : order) {
    const std::string& name = opt.constraints.names[c];
    const Vec3& v = rgb[c];
    const double eps = 1e-9;
    if (v[0] < -eps || v[1] < -eps || v[2] < -eps || v[0] > 1 + eps || v[1] > 1 + eps || v[2] > 1 + eps) {
      status[c] = ConstraintStatus::OutsideCube;
      char buf[160];
      std::snprintf(buf, sizeof buf, " (RGB %.4f %.4f %.4f)", v[0], v[1], v[2]);
      rep.outside.push_back(name + buf);
      continue;
    }
    int64_t twin = -1;
    for (size_t o : kept) {
      double d = 0;
      for (int a = 0; a < 3; ++a) d = std::max(d, std::abs(double(frgb[c][a]) - double(frgb[o][a])));
      if (d <= tol) {
        twin = int64_t(o);
        break;
      }
    }
    if (twin >= 0) {
      make_metamer(c, size_t(twin));
      continue;
    }
    const VoxelPosition p = locate(res, frgb[c].data());
    const size_t voxel = (size_t(p.i[2]) * (res - 1) + p.i[1]) * (res - 1) + p.i[0];
    std::vector<size_t>& owners = in_voxel[voxel];
    if (!adaptive && !owners.empty()) {
      status[c] = ConstraintStatus::Collision;
      rep.collisions.push_back(name + " (shares its voxel with " + opt.constraints.names[owners[0]] + ")");
      continue;
    }
    owners.push_back(c);
    kept.push_back(c);
  }
  // Refinement of crowded voxels (adaptive).
  std::vector<RefinedVoxel> refined;
  for (auto& [voxel, owners] : in_voxel) {
    if (owners.size() < 2) continue;
    std::vector<std::array<double, 3>> t(owners.size());
    for (size_t i = 0; i < owners.size(); ++i) {
      int vi[3];
      local_position(res, frgb[owners[i]].data(), vi, t[i].data());
    }
    std::vector<int> shares;
    refined.push_back(refine_voxel(uint32_t(voxel), t, max_depth, shares));
    std::vector<size_t> still;
    for (size_t i = 0; i < owners.size(); ++i) {
      if (shares[i] >= 0) make_metamer(owners[i], owners[shares[i]]);
      else still.push_back(owners[i]);
    }
    owners = still;
  }
  const CellTree tree(res, refined);
  const size_t points = tree.point_count();
  for (size_t c = 0; c < k; ++c)
    if (status[c] == ConstraintStatus::Seeded) {
      if (!choice[c].sufficient) ++rep.insufficient_moments;
      ++rep.seeded_constraints;
    }
  rep.refined_voxels = refined.size();
  rep.fine_points = points - lattice.size();
  rep.cells_per_depth = tree.cells_per_depth();
  for (size_t p = lattice.size(); p < points; ++p) rep.hanging_points += tree.hanging(p);

  // Targets of the fine points (gamut-mapped like the top lattice's).
  {
    const auto tg = Clock::now();
    target.resize(points);
    mapped.resize(points, 0);
    tbb::parallel_for(lattice.size(), points, [&](size_t i) {
      const auto c = tree.rgb(i);
      const Vec3 v = {c[0], c[1], c[2]};
      if (gamut.contains(v)) {
        target[i] = v;
      } else {
        target[i] = gamut.map_into(v, depth);
        mapped[i] = 1;
      }
    });
    for (size_t i = lattice.size(); i < points; ++i) rep.gamut_mapped += mapped[i];
    rep.seconds_gamut += since(tg);
  }

  // Seeded corner fits: all 8 corners of each constraint's cell (a top
  // voxel or an octree leaf), in parallel.
  struct CornerJob {
    size_t constraint, point;
  };
  std::vector<CornerJob> jobs;
  for (size_t c = 0; c < k; ++c) {
    if (status[c] != ConstraintStatus::Seeded) continue;
    int vi[3];
    double tl[3];
    local_position(res, frgb[c].data(), vi, tl);
    const uint32_t voxel = uint32_t((size_t(vi[2]) * (res - 1) + vi[1]) * (res - 1) + vi[0]);
    const int r = tree.refined_index(voxel);
    if (r >= 0) {
      const TreeLeaf& leaf = tree.leaves()[tree.find_leaf(size_t(r), tl)];
      for (int q = 0; q < 8; ++q) jobs.push_back({c, leaf.corner[q]});
    } else {
      const size_t base = lattice.index(vi[0], vi[1], vi[2]);
      for (int q = 0; q < 8; ++q)
        jobs.push_back({c, base + (q & 1) + size_t(q >> 1 & 1) * res + size_t(q >> 2 & 1) * res * res});
    }
  }
  std::vector<Fitted> corner_fit(jobs.size());
  std::atomic<size_t> done{0};
  const size_t total_work = jobs.size() + points;
  std::atomic<size_t> failed{0}, polished{0};
  constexpr double kPolishDeltaE = 0.05;
  // The spectrum each corner aims at: the constraint plus the smallest
  // spectral offset that moves its RGB to the corner's, s + B (corner - rgb)
  // (least_norm_basis). B is linear and the same for the 8 corners, so the
  // trilinear blend of the 8 aims at the constraint's RGB is the constraint
  // itself: interpolation returns the seed, and the distance residual no
  // longer fights the colour residuals.
  //
  // The learned fill's prior: every constraint (also those not seeded: they
  // are measured spectra of the same family all the same). With it the
  // offset follows the set's linear model instead (C = P (W P)⁻¹, also
  // linear and shared by the 8 corners, so the seed is still returned): the
  // corners of seeded cells then predict their colours as the fill does.
  const bool learned_asked = opt.fill == FillMethod::Learned;
  // The reach's leave-one-out scores the recalculation's spectrum at each
  // constraint's colour: the colour-only 3-moment fit the fill stores.
  const RecalculationFn recalc = [&](const Vec3& t, const GridSpectrum& prior) {
    return averaged_spectrum({fill_fit(ctx, sigmoid_fitter, t, prior)});
  };
  // Storage of the learned fill: the learned basis (8 binary16 coefficients
  // in the 16-byte record, learned_moments 0, the default) or moments.
  const bool basis_asked = learned_asked && opt.learned_moments == 0 && !spectra.empty();
  const LearnedBasis basis = basis_asked ? LearnedBasis::learn(spectra, res) : LearnedBasis();
  // The reach's leave-one-out scores what the basis stores. A basis of
  // 7 directions from a small set holds each of its spectra almost
  // exactly, so up to kLooBasisMax constraints the left-out one gets a
  // basis learned without it; above, one constraint moves it little.
  constexpr size_t kLooBasisMax = 64;
  std::vector<LearnedBasis> loo_bases;
  if (basis_asked && spectra.size() <= kLooBasisMax && opt.learned.reach <= 0)
    for (size_t j = 0; j < spectra.size(); ++j) {
      std::vector<GridSpectrum> s = spectra;
      s.erase(s.begin() + std::ptrdiff_t(j));
      loo_bases.push_back(LearnedBasis::learn(s, res));
    }
  StorageFn store;
  if (basis_asked)
    store = [&](size_t j, const Vec3& t, const GridSpectrum& aim) {
      const LearnedBasis& b = loo_bases.empty() ? basis : loo_bases[j];
      const LearnedBasis::Result r = b.fit(to_rgb, t, aim);
      return r.ok ? b.spectrum(r.code) : aim;
    };
  const LearnedPrior learned_prior(to_rgb, learned_asked ? spectra : std::vector<GridSpectrum>{},
                                   learned_asked ? rgb : std::vector<Vec3>{}, opt.learned, obs, recalc, store);
  // Leave-one-out chose reach 0: the fill declines, and the cube is the
  // recalculation's (seeded corners, fill and storage alike).
  const bool learned = learned_asked && !learned_prior.empty() && !learned_prior.declined();
  const std::array<GridSpectrum, 3> offset_basis = learned ? learned_prior.correction() : least_norm_basis(to_rgb);
  const bool use_basis = learned && basis_asked;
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
    if (f.ok && f.delta_e > kPolishDeltaE) {
      // The distance residual held the colour back (typically an aim
      // clamped to [0, 1]): polish the colour from where the joint fit
      // ended, same |c|, colour residuals only, so the shape stays near it.
      Fitted g = fit_point(ctx, target[job.point], f.moments, nullptr, 20);
      if (g.ok && g.delta_e < f.delta_e) f = std::move(g);
      ++polished;
    }
    if (!f.ok || f.delta_e > 0.5) {
      // The paper's fallback: store the corner with 3 coefficients, from the
      // constraint's spectrum recalculated, colour residuals only.
      // Like a fill point it restarts from the sigmoid spectrum and grows to
      // 4..8 moments where 3 cannot reach the colour (saturated corners).
      ++failed;
      f = fill_fit(ctx, sigmoid_fitter, target[job.point], spectra[job.constraint]);
    }
    corner_fit[j] = std::move(f);
    const size_t d = ++done;
    if (progress && d % 64 == 0) progress(d, total_work);
  });
  rep.seeded_corners = jobs.size();
  rep.failed_corners = failed;
  rep.polished_corners = polished;
  for (const Fitted& f : corner_fit) rep.worst_corner_delta_e = std::max(rep.worst_corner_delta_e, f.delta_e);
  rep.seconds_seeding = since(t);

  // Per lattice point: its representations, with constraint ids.
  t = Clock::now();
  std::vector<std::vector<Fitted>> reps(points);
  std::vector<std::vector<int32_t>> ids(points);
  std::vector<size_t> seeds;
  for (size_t j = 0; j < jobs.size(); ++j) {
    const size_t p = jobs[j].point;
    if (reps[p].empty() && p < lattice.size()) seeds.push_back(p);
    reps[p].push_back(corner_fit[j]);
    ids[p].push_back(static_cast<int32_t>(jobs[j].constraint));
  }
  const bool unconstrained = jobs.empty();
  std::atomic<size_t> learned_points{0}, learned_fallbacks{0}, learned_far{0};
  // Below this confidence the learned spectrum is left out altogether: the
  // point is filled exactly as by the recalculation.
  constexpr double kMinConfidence = 0.05;
  const double learned_tolerance = std::min(0.01, opt.max_delta_e);
  auto fill_point = [&](const Vec3& tgt, const GridSpectrum& generic) -> Fitted {
    // Greys stay exactly flat (the renderer's white lights rely on it).
    const bool grey = tgt[0] == tgt[1] && tgt[1] == tgt[2];
    if (use_basis) {
      // Every dense record of a learned-basis cube is a code (the lookup's
      // fast path reads one kind): far from the constraints, and for
      // greys (flat exactly: h_0 only), the recalculation's spectrum in the
      // basis. A point the basis cannot give its colour within the
      // tolerance keeps the recalculation's moments (a tabulated row).
      auto as_fitted = [&](const LearnedBasis::Result& r) {
        Fitted f;
        f.basis = &basis;
        f.code = r.code;
        f.delta_e = r.delta_e;
        f.ok = r.ok;
        return f;
      };
      const Vec3& white = to_rgb.colorimeter().white();
      if (grey) {
        LearnedBasis::Result r;
        r.code = basis.flat(tgt[0]);
        r.delta_e = ciede2000(xyz_to_lab(to_rgb.rgb_to_xyz(tgt), white),
                              xyz_to_lab(to_rgb.colorimeter().xyz(basis.spectrum(r.code)), white));
        r.ok = true;
        if (r.delta_e <= learned_tolerance) return as_fitted(r);
      }
      const LearnedPrior::Prediction pr = learned_prior.predict(tgt);
      const bool near = pr.confidence >= kMinConfidence && !grey;
      GridSpectrum aim = generic;
      if (near)
        for (int i = 0; i < kGridCount; ++i) aim[i] = pr.confidence * pr.spectrum[i] + (1 - pr.confidence) * generic[i];
      learned_prior.correct_to(aim, tgt);
      const LearnedBasis::Result r = basis.fit(to_rgb, tgt, aim);
      if (r.ok && r.delta_e <= learned_tolerance) {
        ++(near ? learned_points : learned_far);
        return as_fitted(r);
      }
      ++learned_fallbacks;
      return fill_fit(ctx, sigmoid_fitter, tgt, generic);
    }
    if (!learned || learned_prior.empty() || grey) return fill_fit(ctx, sigmoid_fitter, tgt, generic);
    const LearnedPrior::Prediction pr = learned_prior.predict(tgt);
    if (pr.confidence < kMinConfidence) return fill_fit(ctx, sigmoid_fitter, tgt, generic);
    // Blend towards the generic prior by the confidence, back to the
    // target's RGB along the linear model; its first |c| moments (bounded
    // MESE: the smoothest spectrum with them, always in [0, 1]) start a
    // colour-only LM fit, whose steps are the smallest changes of the
    // moments that restore the colour. (Restoring it instead by moving the
    // aim along the linear model and taking moments again, cheaper per
    // round, measured worse: CES-99 2-fold held-out mean 1.35 against 1.15,
    // MOMENT_CUBE.md.)
    GridSpectrum aim;
    for (int i = 0; i < kGridCount; ++i) aim[i] = pr.confidence * pr.spectrum[i] + (1 - pr.confidence) * generic[i];
    learned_prior.correct_to(aim, tgt);
    // Joint fit, colour and distance to the aim (as the seeded corners):
    // with few moments (4: the 16-byte record) the one or more moments the
    // colour leaves free then follow the aim's shape; a colour-only polish
    // from there where the joint fit left the colour off.
    Fitted f = fit_point(ctx, tgt, trigonometric_moments(aim, opt.learned_moments), &aim, 8, 4);
    if (f.ok && f.delta_e > learned_tolerance) {
      Fitted g = fit_point(ctx, tgt, f.moments, nullptr, 10);
      if (g.ok && g.delta_e < f.delta_e) f = std::move(g);
    }
    if (f.ok && f.delta_e <= learned_tolerance) {
      ++learned_points;
      return f;
    }
    ++learned_fallbacks;
    Fitted g = fill_fit(ctx, sigmoid_fitter, tgt, generic);
    return f.ok && f.delta_e < g.delta_e && f.delta_e <= opt.max_delta_e ? f : g;
  };
  if (seeds.empty()) seeds = lattice.centre_points();
  std::vector<double> fill_de(points, 0.0);
  auto store_fill = [&](size_t idx, Fitted f) {
    fill_de[idx] = f.delta_e;  // against the (mapped) target
    reps[idx].push_back(std::move(f));
    ids[idx].push_back(kNoConstraint);
    const size_t d = ++done;
    if (progress && d % 256 == 0) progress(d, total_work);
  };
  // The top lattice: breadth-first layers from the seeded points (Sec. 3.3.1).
  const Propagation prop = propagate_from(lattice, seeds);
  for (size_t layer = 0; layer < prop.layers.size(); ++layer) {
    const std::vector<size_t>& layer_points = prop.layers[layer];
    tbb::parallel_for(size_t(0), layer_points.size(), [&](size_t n) {
      const size_t idx = layer_points[n];
      if (!reps[idx].empty()) return;  // seeded
      const Vec3& tgt = target[idx];
      // Coefficient recalculation: the priors' spectra, each the equal-part
      // average of its representations, averaged.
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
      store_fill(idx, fill_point(tgt, prior));
    });
  }
  // The fine points of refined voxels, coarse levels first: the prior is
  // the coefficient recalculation of the coarser corners' spectra, blended
  // at the point (hanging corners take their coarse face's spectrum).
  auto spectrum_of = [&](size_t p) {
    if (!tree.hanging(p)) return averaged_spectrum(reps[p]);
    GridSpectrum s{};
    for (const auto& [q, w] : tree.stencil(p)) {
      const GridSpectrum a = averaged_spectrum(reps[q]);
      for (int i = 0; i < kGridCount; ++i) s[i] += w * a[i];
    }
    return s;
  };
  std::map<int, std::vector<size_t>> by_level;
  for (size_t p = lattice.size(); p < points; ++p)
    if (!tree.hanging(p) && reps[p].empty()) by_level[tree.level(p)].push_back(p);
  // A plain loop variable, not a structured binding: clang 14 refuses to
  // capture structured bindings in lambdas (C++20 allows it, P1091).
  for (const auto& level_points : by_level) {
    const std::vector<size_t>& fine = level_points.second;
    tbb::parallel_for(size_t(0), fine.size(), [&](size_t n) {
      const size_t idx = fine[n];
      GridSpectrum prior{};
      for (const auto& [q, w] : tree.parent_stencil(idx)) {
        const GridSpectrum s = spectrum_of(q);
        for (int i = 0; i < kGridCount; ++i) prior[i] += w * s[i];
      }
      store_fill(idx, fill_point(target[idx], prior));
    });
    rep.filled_fine_points += fine.size();
  }
  for (size_t i = 0; i < points; ++i) {
    if (ids[i].size() == 1 && ids[i][0] == kNoConstraint) {
      ++rep.filled_points;
      rep.worst_fill_delta_e = std::max(rep.worst_fill_delta_e, fill_de[i]);
      rep.fill_above_0_1 += fill_de[i] > 0.1;
      rep.fill_more_moments += reps[i][0].moments.size() > 3;
    }
  }
  rep.learned_points = learned_points;
  rep.learned_far_points = learned_far;
  rep.learned_directions = use_basis ? basis.learned_directions() : 0;
  rep.learned_neighbours = learned_prior.neighbours();
  rep.learned_bandwidth = learned_prior.bandwidth();
  rep.learned_loo_de = learned_prior.loo_delta_e();
  rep.learned_loo_de_fixed = learned_prior.loo_delta_e_fixed();
  rep.learned_fallbacks = learned_fallbacks;
  rep.learned_reach = learned_prior.reach();
  rep.learned_loo_reach_de = learned_prior.loo_reach_delta_e();
  rep.learned_loo_recalc_de = learned_prior.loo_recalc_delta_e();
  rep.seconds_fitting = since(t);
  if (progress) progress(total_work, total_work);

  CubeHeader h;
  h.model = CubeModel::Moment;
  h.space = opt.space;
  h.res = res;
  h.max_delta_e = opt.max_delta_e;
  h.illuminant = il.name;
  std::string fill_setting = "3-moments";
  if (learned_asked && !learned) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "learned(declined:loo-reach=0,k=%d,bandwidth=%g)", learned_prior.neighbours(),
                  learned_prior.bandwidth());
    fill_setting = buf;
  }
  if (learned) {
    char buf[160];
    char storage[48];
    if (use_basis) std::snprintf(storage, sizeof storage, "basis8-fp16(%d learned)", basis.learned_directions());
    else std::snprintf(storage, sizeof storage, "moments=%d", opt.learned_moments);
    std::snprintf(buf, sizeof buf, "learned(k=%d,bandwidth=%g%s,reach=%g,%s,%s)", learned_prior.neighbours(),
                  learned_prior.bandwidth(), std::isnan(learned_prior.loo_delta_e()) ? "" : ",loo",
                  learned_prior.reach(), storage, learned_prior.uses_linear_model() ? "pca3" : "least-norm");
    fill_setting = buf;
  }
  char tol_text[32];
  std::snprintf(tol_text, sizeof tol_text, "%g", tol);
  h.settings = "constraints=" + opt.constraints_source +
               ";max_coefficients=" + std::to_string(opt.max_coefficients) +
               ";max_sample_error=" + std::to_string(opt.max_sample_error) + ";solver=ceres::TinySolver;residual=CIELAB+RMS-distance;"
               "fill=" + fill_setting + ";gamut=node-clip-depth-" + std::to_string(depth) +
               ";structure=" + (adaptive ? "adaptive" : "uniform") + ";metamer_tolerance=" + tol_text +
               (unconstrained ? ";unconstrained" : "") + (obs.name != "cie1931-2" ? ";observer=" + obs.name : "");
  MomentCube::Builder b(h, opt.constraints.names, status, metamer_of,
                        adaptive ? CubeStructure::Adaptive : CubeStructure::Uniform, adaptive ? max_depth : 0, refined);
  if (use_basis) b.set_basis(basis);
  for (size_t i = 0; i < points; ++i) {
    for (size_t r = 0; r < reps[i].size(); ++r) {
      if (reps[i][r].basis) b.add_basis(ids[i][r], reps[i][r].code);
      else b.add(ids[i][r], reps[i][r].moments, reps[i][r].lagrange);
    }
    b.end_point();
  }
  for (size_t c = 0; c < k; ++c) {
    if (status[c] != ConstraintStatus::Seeded) continue;
    b.add_seed(c, frgb[c].data(), choice[c].moments, choice[c].lagrange);
  }
  rep.points = points;
  rep.seconds_total = since(t_start);
  if (report_out) *report_out = rep;
  return b.finish();
}

}  // namespace prism
