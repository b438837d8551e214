// Fitting and evaluating cubes from Python: fit_moment_cube and
// fit_sigmoid_cube parse their keyword arguments with the options of
// `prism fit` (tools/fit_cli.h: the same checks and messages) and call the
// same fitters; evaluate() is `prism eval`'s round trip (uplift/evaluation.h)
// as arrays; read_spectra reads a spectra CSV.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "common/error.h"
#include "python/background.h"
#include "python/cube.h"
#include "python/module.h"
#include "tools/cli_errors.h"
#include "tools/eval_cli.h"
#include "tools/fit_cli.h"
#include "uplift/evaluation.h"
#include "uplift/moment_cube.h"

namespace prism::python {
namespace {

// Parses argv with the options of `prism fit`; CLI11's own messages for
// unknown options or bad values become prism.Error.
std::shared_ptr<cli::FitCliOptions> parse_fit(std::vector<std::string> argv) {
  CLI::App app{"prism"};
  auto opt = cli::add_fit_options(app.add_subcommand("fit"), /*output_required=*/false);
  argv.insert(argv.begin(), {"prism", "fit"});
  cli::parse_as_prism(app, argv);
  return opt;
}

std::vector<std::string> fit_argv(const char* model, const py::kwargs& kw) {
  std::vector<std::string> argv = {"--model", model};
  const std::vector<std::string> rest = kwargs_to_argv(kw, {"progress"});
  argv.insert(argv.end(), rest.begin(), rest.end());
  return argv;
}

py::object progress_of(const py::kwargs& kw) { return kw.contains("progress") ? py::object(kw["progress"]) : py::none(); }

// Runs `fit` (cli::run_*_fit) on a worker thread with the GIL released and
// progress= called with the fraction done; the cube, its report, and its
// file when output= was given.
std::shared_ptr<Cube> fitted_cube(const cli::FitCliOptions& opt, const py::kwargs& kw, const char* what,
                                  const std::function<cli::FitResult(const cli::FitProgress&)>& fit) {
  cli::FitResult result;
  std::atomic<double> fraction{0};
  BackgroundJob job;
  job.fraction = &fraction;
  job.progress = progress_of(kw);
  job.work = [&] { result = fit([&](size_t d, size_t t) { fraction.store(t ? double(d) / t : 0); }); };
  run_in_background(job);
  auto cube = Cube::from_bytes(std::move(result.bytes), what);
  cube->report = result.report;
  if (!opt.output.empty()) write_file_atomically(opt.output, cube->bytes);
  return cube;
}

std::shared_ptr<Cube> fit_sigmoid(const py::kwargs& kw) {
  auto opt = parse_fit(fit_argv("sigmoid", kw));
  const SigmoidFitOptions o = cli::sigmoid_fit_options(*opt);
  auto cube = fitted_cube(*opt, kw, "fitted sigmoid cube",
                          [&](const cli::FitProgress& p) { return cli::run_sigmoid_fit(*opt, o, p); });
  cube->report += "\n";
  return cube;
}

std::shared_ptr<Cube> fit_moment(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                                 const py::handle& source, const py::kwargs& kw) {
  std::vector<std::string> argv = fit_argv("moment", kw);
  // The constraints: a CSV path (read as `prism fit` reads it) or arrays.
  const bool path = is_path(wavelengths);
  if (path) {
    if (!values.is_none()) throw Error("constraints: a CSV path takes no values array");
    argv.push_back("--constraints");
    argv.push_back(path_text(wavelengths));
  }
  auto opt = parse_fit(argv);
  MomentFitOptions o;
  if (path) {
    o = cli::moment_fit_options(*opt);
  } else {
    if (values.is_none()) throw Error("constraints: give wavelengths and values (or a CSV path)");
    const SpectraTable t = spectra_from_arrays(wavelengths, values, names, "constraints");
    o = cli::moment_fit_options(*opt, &t);
  }
  // Recorded in the cube's settings (constraints=...): the CSV path gives
  // the bytes `prism fit --constraints PATH` writes.
  if (!source.is_none()) o.constraints_source = path_text(source);
  return fitted_cube(*opt, kw, "fitted moment cube",
                     [&](const cli::FitProgress& p) { return cli::run_moment_fit(*opt, o, p); });
}

std::shared_ptr<Cube> as_cube(const py::handle& h) {
  if (py::isinstance<Cube>(h)) return h.cast<std::shared_ptr<Cube>>();
  return Cube::load(path_text(h));
}

struct Stats {
  double sum = 0, max = 0;
  size_t n = 0, ge1 = 0;
  void add(double d) {
    sum += d, max = std::max(max, d), ++n, ge1 += d >= 1.0;
  }
  py::dict dict() const {
    py::dict d;
    d["mean"] = n ? sum / n : 0.0, d["share_ge_1"] = n ? double(ge1) / n : 0.0, d["max"] = max;
    d["round_trips"] = n;
    return d;
  }
};

py::dict cross_validate_py(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                           const py::handle& folds, const py::handle& cubes, const py::handle& illuminants,
                           const std::string& interp, int threads, const py::kwargs& kw);

py::list round_trip_scores(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                           const py::handle& cubes, const py::handle& illuminants, const std::string& interp);

// evaluate(): the round trips, or with cross_validate=K prism.cross_validate
// (the fit options as keywords, refused without it as by prism eval).
py::object evaluate(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                    const py::handle& cubes, const py::handle& illuminants, const std::string& interp,
                    const py::handle& folds, const py::kwargs& kw) {
  if (!folds.is_none()) {
    py::kwargs rest;
    int threads = 0;
    for (const auto& [k, v] : kw) {
      if (k.cast<std::string>() == "threads") threads = v.cast<int>();
      else rest[k] = v;
    }
    return cross_validate_py(wavelengths, values, names, folds, cubes, illuminants, interp, threads, rest);
  }
  if (kw.size()) {
    std::vector<std::string> argv = {"prism", "eval"};
    const std::vector<std::string> rest = kwargs_to_argv(kw);
    argv.insert(argv.end(), rest.begin(), rest.end());
    CLI::App app{"prism"};
    cli::EvalCvCliOptions opt;
    CLI::App* sub = app.add_subcommand("eval");
    cli::add_eval_cv_options(sub, opt);
    cli::parse_as_prism(app, argv);  // unknown keywords: the CLI's message
    for (const char* o : cli::eval_cv_only_options())
      if (sub->count(o) > 0) throw Error(std::string(o) + ": only with --cross-validate");
  }
  if (cubes.is_none()) throw Error("--cube: at least one cube (or --cross-validate K)");
  return round_trip_scores(wavelengths, values, names, cubes, illuminants, interp);
}

py::list round_trip_scores(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                           const py::handle& cubes, const py::handle& illuminants, const std::string& interp) {
  const SpectraTable table = is_path(wavelengths)
                                 ? read_spectra_csv(path_text(wavelengths), SpectrumKind::Reflectance)
                                 : spectra_from_arrays(wavelengths, values, names, "constraints");
  const std::vector<std::string> ils = py::isinstance<py::str>(illuminants)
                                           ? split_illuminant_list(illuminants.cast<std::string>())
                                           : illuminants.cast<std::vector<std::string>>();
  if (ils.empty()) throw Error("--illuminants: empty list");
  for (const auto& n : ils) illuminant(n);  // fail early on a bad name, as prism eval
  if (interp != "coeff" && interp != "spectral") throw Error("--interp: '" + interp + "' is not one of coeff, spectral");
  std::vector<std::shared_ptr<Cube>> list;
  if (is_path(cubes) || py::isinstance<Cube>(cubes)) list.push_back(as_cube(cubes));
  else
    for (const py::handle c : cubes) list.push_back(as_cube(c));
  if (list.empty()) throw Error("--cube: no cube given");
  py::list out;
  for (const auto& cube : list) {
    const Uplifter& up = cube->uplifter(interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra);
    // As prism eval: constraints a moment cube did not seed are listed and excluded.
    std::vector<bool> seeded(table.names.size(), true);
    std::vector<std::string> unseeded;
    if (cube->header.model == CubeModel::Moment) {
      const auto& mc = static_cast<const MomentCube&>(cube->uplifter(Interpolation::Spectra));
      std::map<std::string, ConstraintStatus> st;
      for (size_t i = 0; i < mc.constraint_names().size(); ++i) st[mc.constraint_names()[i]] = mc.constraint_status()[i];
      for (size_t c = 0; c < table.names.size(); ++c) {
        auto it = st.find(table.names[c]);
        seeded[c] = it != st.end() && it->second == ConstraintStatus::Seeded;
        if (!seeded[c]) unseeded.push_back(table.names[c]);
      }
    }
    std::vector<RoundTrip> rt;
    {
      py::gil_scoped_release release;
      rt = round_trips(up, cube->header, table, seeded, ils);
    }
    const size_t k = table.names.size(), n = ils.size();
    py::array_t<double> de({k, n});
    std::fill(de.mutable_data(), de.mutable_data() + k * n, NAN);
    std::map<std::string, size_t> row, col;
    for (size_t c = 0; c < k; ++c) row[table.names[c]] = c;
    for (size_t i = 0; i < n; ++i) col[ils[i]] = i;
    std::map<std::string, Stats> per;
    Stats all;
    for (const RoundTrip& r : rt) {
      de.mutable_data()[row[r.constraint] * n + col[r.illuminant]] = r.delta_e;
      if (!r.seeded) continue;
      per[r.illuminant].add(r.delta_e);
      all.add(r.delta_e);
    }
    py::dict d, pi;
    for (const auto& name : ils) pi[py::str(name)] = per[name].dict();
    py::array_t<bool> seeded_a(static_cast<py::ssize_t>(k));
    for (size_t c = 0; c < k; ++c) seeded_a.mutable_data()[c] = seeded[c];
    d["cube"] = cube->source, d["description"] = up.describe();
    d["constraints"] = table.names, d["illuminants"] = ils;
    d["delta_e00"] = de, d["seeded"] = seeded_a, d["unseeded"] = unseeded;
    d["per_illuminant"] = pi, d["overall"] = all.dict();
    out.append(d);
  }
  return out;
}

py::dict stats_dict(const ScoreStats& s) {
  py::dict d;
  d["mean"] = s.mean(), d["share_ge_1"] = s.share(), d["max"] = s.max, d["round_trips"] = s.n;
  return d;
}

// `prism eval --cross-validate K`: the keywords are parsed by the command
// line's own definitions (tools/eval_cli.h), the folds, fits and scores are
// uplift/cross_validation.h's, run with the GIL released.
py::dict cross_validate_py(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                           const py::handle& folds, const py::handle& cubes, const py::handle& illuminants,
                           const std::string& interp, int threads, const py::kwargs& kw) {
  const bool path = is_path(wavelengths);
  const SpectraTable table = path ? read_spectra_csv(path_text(wavelengths), SpectrumKind::Reflectance)
                                  : spectra_from_arrays(wavelengths, values, names, "constraints");
  std::vector<std::string> argv = {"prism", "eval", "--cross-validate", argument_text(folds)};
  const std::vector<std::string> rest = kwargs_to_argv(kw);
  argv.insert(argv.end(), rest.begin(), rest.end());
  CLI::App app{"prism"};
  cli::EvalCvCliOptions opt;
  cli::add_eval_cv_options(app.add_subcommand("eval"), opt);
  cli::parse_as_prism(app, argv);
  const std::vector<std::string> ils = py::isinstance<py::str>(illuminants)
                                           ? split_illuminant_list(illuminants.cast<std::string>())
                                           : illuminants.cast<std::vector<std::string>>();
  if (ils.empty()) throw Error("--illuminants: empty list");
  for (const auto& n : ils) illuminant(n);  // fail early on a bad name, as prism eval
  if (table.names.empty()) throw Error((path ? path_text(wavelengths) : std::string("constraints")) + ": no spectra");
  if (interp != "coeff" && interp != "spectral") throw Error("--interp: '" + interp + "' is not one of coeff, spectral");
  if (threads < 0) throw Error("--threads: must be at least 0");
  const Interpolation in = interp == "coeff" ? Interpolation::Coefficients : Interpolation::Spectra;
  const std::vector<int> fold_of = cross_validation_folds(table.names.size(), opt.folds, opt.seed);
  std::vector<CvCandidate> cands = cli::eval_cv_fit_candidates(opt, path ? path_text(wavelengths) : "constraints");
  std::vector<std::shared_ptr<Cube>> fixed;  // kept alive during the run
  if (!cubes.is_none()) {
    if (is_path(cubes) || py::isinstance<Cube>(cubes)) fixed.push_back(as_cube(cubes));
    else
      for (const py::handle c : cubes) fixed.push_back(as_cube(c));
  }
  for (const auto& c : fixed) {
    CvCandidate cand;
    cand.label = c->source;
    cand.header = c->header;
    cand.cube = std::shared_ptr<const Uplifter>(c, &c->uplifter(in));
    cands.push_back(std::move(cand));
  }
  std::vector<CvScores> scores;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    const auto t0 = std::chrono::steady_clock::now();
    scores = cross_validate(table, fold_of, opt.folds, cands, ils);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const size_t n = table.names.size(), m = ils.size();
  const std::vector<bool> all(n, true);
  py::list out;
  for (const CvScores& s : scores) {
    const ScoreSummary su = summarise_scores(s.delta_e, m, all);
    py::array_t<double> de({n, m});
    std::copy(s.delta_e.begin(), s.delta_e.end(), de.mutable_data());
    py::dict pi;
    for (size_t i = 0; i < m; ++i) pi[py::str(ils[i])] = stats_dict(su.per[i]);
    py::dict d;
    d["candidate"] = s.label, d["fits"] = s.fits, d["fit_seconds"] = s.fit_seconds;
    d["delta_e00"] = de, d["per_illuminant"] = pi, d["overall"] = stats_dict(su.all);
    out.append(d);
  }
  py::array_t<int> fa(static_cast<py::ssize_t>(n));
  std::copy(fold_of.begin(), fold_of.end(), fa.mutable_data());
  py::dict r;
  r["folds"] = opt.folds, r["seed"] = opt.seed, r["constraints"] = table.names, r["illuminants"] = ils;
  r["fold_of"] = fa, r["seconds"] = seconds, r["candidates"] = out;
  return r;
}

}  // namespace

void register_fitting(py::module_& m) {
  m.def("fit_sigmoid_cube", &fit_sigmoid,
        R"(fit_sigmoid_cube(*, space='srgb', lattice=64, illuminant=None, threads=0, output=None, progress=None) -> Cube

Fits a JH19 sigmoid cube: `prism fit --model sigmoid` with the same options
(keyword names are the CLI's with '_' for '-'; the same checks and messages).
output: also write the cube file. progress: called with the fraction done.
The cube's .report holds what `prism fit` prints; .save(path) writes the file
`prism fit -o` writes (the same bytes).)");
  m.def("fit_moment_cube", &fit_moment, py::arg("wavelengths"), py::arg("values") = py::none(),
        py::arg("names") = py::none(), py::kw_only(), py::arg("source") = py::none(),
        R"(fit_moment_cube(wavelengths, values, names=None, *, source=None, space='srgb', lattice=32,
    illuminant=None, max_storage_de=0.1, fill=None, max_coefficients=64, max_sample_error=0.01,
    structure='adaptive', metamer_tolerance=1e-5, keep=None, threads=0, output=None,
    progress=None) -> Cube

Fits a constrained moment cube: `prism fit --model moment` with the same options.
The constraints are spectra as arrays — wavelengths (N,) nm, values (K, N) one
reflectance per row, names (K) — or a spectra CSV path as the first argument.
keep: a name or list of names (repeatable --keep). source: the name recorded in
the cube's settings as constraints=... (default: the CSV path, or 'constraints');
pass the CSV path to get the same bytes as `prism fit --constraints PATH`.)");
  m.def("evaluate", &evaluate, py::arg("wavelengths"), py::arg("values") = py::none(), py::arg("names") = py::none(),
        py::kw_only(), py::arg("cubes") = py::none(), py::arg("illuminants") = "table1", py::arg("interp") = "spectral",
        py::arg("cross_validate") = py::none(),
        R"(What `prism eval` computes, as arrays: the round-trip ΔE00 of every constraint
(spectra as arrays, or a CSV path as the first argument) through each cube (Cube
objects, paths or builtin names) under each illuminant ('table1', 'A,D65', a list).

Returns one dict per cube: cube, description, constraints, illuminants,
delta_e00 (constraints x illuminants; also for unseeded constraints), seeded (bool
per constraint), unseeded (names excluded from the statistics, as prism eval),
per_illuminant {name: {mean, share_ge_1, max, round_trips}} and overall.

cross_validate=K (`prism eval --cross-validate K`): returns prism.cross_validate's
dict instead; its options (seed, fill, lattice, ...) are keywords here too.)");
  m.def("cross_validate", &cross_validate_py, py::arg("wavelengths"), py::arg("values") = py::none(),
        py::arg("names") = py::none(), py::kw_only(), py::arg("folds"), py::arg("cubes") = py::none(),
        py::arg("illuminants") = "table1", py::arg("interp") = "spectral", py::arg("threads") = 0,
        R"(cross_validate(wavelengths, values=None, names=None, *, folds, cubes=None, illuminants='table1',
    interp='spectral', threads=0, seed=1, fill='recalc,learned', lattice=32, space='srgb',
    structure='adaptive', max_storage_de=0.1, learned_neighbours=0, learned_bandwidth=0,
    learned_reach=0, learned_moments=0) -> dict

`prism eval --cross-validate K`: the constraints (arrays, or a CSV path as the
first argument) are split into `folds` seeded folds; per --fill method a moment
cube is fitted on K-1 folds and scores the held-out one, as do the fixed `cubes`.
The other keywords are the CLI's options (same checks and messages).

Returns {folds, seed, constraints, illuminants, fold_of (fold per constraint),
seconds, candidates: [{candidate, fits, fit_seconds, delta_e00 (constraints x
illuminants, each by the cube that did not see it), per_illuminant {name: {mean,
share_ge_1, max, round_trips}}, overall}]}, the numbers of `prism eval --json`.)");
  m.def("read_spectra",
        [](const std::filesystem::path& path, const std::string& kind) {
          const SpectraTable t = read_spectra_csv(path.string(), kind == "emission" ? SpectrumKind::Emission : SpectrumKind::Reflectance);
          py::array_t<double> v({t.names.size(), t.wavelengths.size()});
          for (size_t c = 0; c < t.names.size(); ++c)
            std::copy(t.columns[c].begin(), t.columns[c].end(), v.mutable_data() + c * t.wavelengths.size());
          return py::make_tuple(py::array(py::cast(t.wavelengths)), v, t.names);
        },
        py::arg("path"), py::arg("kind") = "reflectance",
        R"(Reads a spectra CSV (README, "Spectra CSV"): returns (wavelengths (N,), values (K, N), names).)");
  m.def("write_spectra",
        [](const std::filesystem::path& path, const py::handle& w, const py::handle& v, const py::handle& names, const std::string& comment) {
          write_spectra_csv(path.string(), spectra_from_arrays(w, v, names, path.string()), comment);
        },
        py::arg("path"), py::arg("wavelengths"), py::arg("values"), py::arg("names") = py::none(), py::arg("comment") = "",
        "Writes spectra (values (K, N), one per row) as a spectra CSV, atomically.");
}

}  // namespace prism::python
