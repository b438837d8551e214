// prism mismatch --rgb IN.csv | --texture IMAGE  --from D65 --to FL11 -o DIR
// [--boundary FILE.csv] [--directions N]: the metamer mismatch volume of each
// surface colour (uplift/METAMER_MISMATCH.md), and where the moment and
// sigmoid uplifts sit in it.
#include <CLI/CLI.hpp>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/progress.h"
#include "renderer/film/image_read.h"
#include "renderer/job/compare_sheet.h"
#include "renderer/job/render_job.h"
#include "tools/commands.h"
#include "tools/rgb_csv.h"
#include "uplift/builtin_cubes.h"
#include "uplift/cube_file.h"
#include "uplift/evaluation.h"
#include "uplift/metamer_mismatch.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"
#include "uplift/uplifter.h"

namespace prism::cli {
// A named namespace: the tool's sources are compiled as unity units.
namespace mismatch_cmd {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One uplift's colour under "to" and its place in the volume.
struct UpliftPlace {
  Vec3 lab{};
  double centre_de00 = kNaN;    // ΔE00 to the volume's centre
  double depth = kNaN;          // ray depth (≥ 1: inside)
  double boundary_de00 = kNaN;  // ΔE00 to the boundary along the ray from the centre; < 0 outside
  bool inside = false;
};
constexpr double kInsideTolerance = 0.01;  // ΔE00

struct ColourResult {
  bool realisable = false;
  MismatchVolume volume;
  UpliftPlace moment, sigmoid;
};

// A CSV with header r,g,b (then any further columns are refused).
std::vector<std::array<float, 3>> read_rgb_csv(const std::string& path) {
  std::istringstream in(read_text_file(path, 1u << 30));
  std::string line;
  size_t line_no = 0;
  bool header = false;
  std::vector<std::array<float, 3>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim_csv_blanks(line);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!header) {
      if (line != "r,g,b") throw Error(where + ": header must be 'r,g,b'");
      header = true;
      continue;
    }
    const std::array<float, 3> v = parse_rgb_row(line, where);
    if (rows.size() >= (size_t(1) << 26)) throw Error(path + ": more than 2^26 rows");
    rows.push_back(v);
  }
  if (!header) throw Error(path + ": empty file (no header 'r,g,b')");
  return rows;
}

class Job {
 public:
  Job(const std::string& from, const std::string& to, const std::string& space, int directions, int knot_step,
      const std::string& moment_cube, const std::string& sigmoid_cube, const Observer& obs)
      : from_il_(illuminant(from)), to_il_(illuminant(to)), space_(rgb_space(space)),
        from_rgb_(space_, from_il_, obs), to_(to_il_, obs),
        mm_(Colorimeter(from_il_, obs), to_, directions, knot_step), moment_(load_uplifter(moment_cube)),
        sigmoid_(load_uplifter(sigmoid_cube)) {
    for (const auto* u : {moment_.get(), sigmoid_.get()})
      if (u->space() != space_.id)
        throw Error(u->describe() + ": the cube's space is not " + std::string(space_.name) + " (--space)");
    for (int i = 0; i < kGridCount; ++i) lambdas_[size_t(i)] = float(grid_lambda(i));
    // An uplift matches the RGB under its cube's fitting illuminant only:
    // under another --from it is not a metamer of the surface colour.
    for (const std::string& cube : {moment_cube, sigmoid_cube}) {
      std::string bytes;
      if (const auto* b = builtin_cube(cube)) bytes.assign(b->data(), b->size());
      else bytes = read_text_file(cube, size_t(4) << 30);
      const std::string fitted = illuminant(decode_cube(bytes, cube, false).header.illuminant).name;
      if (fitted != from_il_.name)
        std::fprintf(stderr,
                     "prism: warning: %s was fitted under %s, not --from %s: its uplift need not match the surface "
                     "colour under %s\n",
                     cube.c_str(), fitted.c_str(), from_il_.name.c_str(), from_il_.name.c_str());
    }
  }

  ColourResult compute(const std::array<float, 3>& rgb_in) const {
    ColourResult r;
    float rgb[3];
    for (int k = 0; k < 3; ++k) rgb[k] = std::clamp(rgb_in[size_t(k)], 0.0f, 1.0f);
    const Vec3 x = from_rgb_.rgb_to_xyz({rgb[0], rgb[1], rgb[2]});
    r.volume = mm_.volume(x);
    r.realisable = r.volume.realisable;
    if (!r.realisable) return r;
    r.moment = place(*moment_, rgb, x, r.volume);
    r.sigmoid = place(*sigmoid_, rgb, x, r.volume);
    return r;
  }

  // A measured spectrum: its RGB under "from" (what a texture of it would
  // hold), and where its own colour under "to" sits in that RGB's volume.
  std::array<float, 3> rgb_of(const GridSpectrum& g) const {
    const Vec3 v = from_rgb_.rgb(g);
    return {float(v[0]), float(v[1]), float(v[2])};
  }
  UpliftPlace place_colour(const Vec3& xyz, const Vec3& x, const MismatchVolume& v) const {
    return place_xyz(xyz, x, v);
  }
  Vec3 from_xyz(const std::array<float, 3>& rgb) const {
    return from_rgb_.rgb_to_xyz({std::clamp(rgb[0], 0.0f, 1.0f), std::clamp(rgb[1], 0.0f, 1.0f), std::clamp(rgb[2], 0.0f, 1.0f)});
  }

  const Colorimeter& to() const { return to_; }
  const Illuminant& from_illuminant() const { return from_il_; }
  const Illuminant& to_illuminant() const { return to_il_; }

 private:
  UpliftPlace place(const Uplifter& u, const float rgb[3], const Vec3& x, const MismatchVolume& v) const {
    std::array<float, kGridCount + 3> f{};
    std::array<float, kGridCount + 3> lam{};
    std::copy(lambdas_.begin(), lambdas_.end(), lam.begin());
    for (size_t i = kGridCount; i < lam.size(); ++i) lam[i] = float(kLambdaMax);
    uplift_at(u, rgb, lam.data(), kGridCount, f.data());
    GridSpectrum g;
    for (int i = 0; i < kGridCount; ++i) g[size_t(i)] = f[size_t(i)];
    return place_xyz(to_.xyz(g), x, v);
  }

  UpliftPlace place_xyz(const Vec3& xyz, const Vec3& x, const MismatchVolume& v) const {
    UpliftPlace p;
    p.lab = xyz_to_lab(xyz, to_.white());
    p.centre_de00 = ciede2000(p.lab, v.centre_lab);
    p.depth = mm_.ray_depth(x, v.centre_xyz, xyz);
    if (std::isfinite(p.depth) && p.depth < MetamerMismatch::kMaxDepth) {
      Vec3 b;
      for (int k = 0; k < 3; ++k) b[size_t(k)] = v.centre_xyz[size_t(k)] + p.depth * (xyz[size_t(k)] - v.centre_xyz[size_t(k)]);
      const double de = ciede2000(p.lab, xyz_to_lab(b, to_.white()));
      p.boundary_de00 = p.depth >= 1.0 ? de : -de;
    } else if (std::isfinite(p.depth)) {
      // p at the centre: no ray; the nearest support point instead.
      double de = std::numeric_limits<double>::infinity();
      for (const Vec3& b : v.boundary) de = std::min(de, ciede2000(p.lab, xyz_to_lab(b, to_.white())));
      p.boundary_de00 = de;
    }
    // Inside: on the ray's far side of the colour, or within kInsideTolerance
    // ΔE00 of the boundary (rounding on volumes that collapse to a point).
    p.inside = p.depth >= 1.0 || std::abs(p.boundary_de00) <= kInsideTolerance;
    return p;
  }

  Illuminant from_il_, to_il_;
  const RgbSpace& space_;
  SpectrumToRgb from_rgb_;
  Colorimeter to_;
  MetamerMismatch mm_;
  std::unique_ptr<Uplifter> moment_, sigmoid_;
  std::array<float, kGridCount> lambdas_{};
};

// Computes every colour once, in parallel; each result is written to its
// own slot, so the output does not depend on the thread count.
std::vector<ColourResult> compute_all(const Job& job, const std::vector<std::array<float, 3>>& colours) {
  std::vector<ColourResult> out(colours.size());
  ProgressBar bar(true, int64_t(colours.size()), "mismatch");
  std::atomic<int64_t> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, colours.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) out[i] = job.compute(colours[i]);
    bar.advance(done += int64_t(r.size()));
  });
  bar.finish();
  return out;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct Stats {
  double mean = kNaN, p95 = kNaN, max = kNaN;
};
Stats stats(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double d) { return !std::isfinite(d); }), v.end());
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double d : v) sum += d;
  s.mean = sum / double(v.size());
  s.p95 = v[std::min(v.size() - 1, size_t(0.95 * double(v.size() - 1) + 0.5))];
  s.max = v.back();
  return s;
}

// The summary table of a set of results (weights: pixels per colour).
std::string summary_table(const std::vector<ColourResult>& res, const std::vector<double>& weight) {
  std::vector<double> ext, mc, sc, mb, sb;
  double total = 0, m_in = 0, s_in = 0, unreal = 0;
  for (size_t i = 0; i < res.size(); ++i) {
    const ColourResult& r = res[i];
    total += weight[i];
    if (!r.realisable) {
      unreal += weight[i];
      continue;
    }
    // Weighted statistics by repetition would be large; the table weights by
    // colour, and the shares by pixel.
    ext.push_back(r.volume.extent_de00);
    mc.push_back(r.moment.centre_de00);
    sc.push_back(r.sigmoid.centre_de00);
    mb.push_back(r.moment.boundary_de00);
    sb.push_back(r.sigmoid.boundary_de00);
    m_in += r.moment.inside ? weight[i] : 0;
    s_in += r.sigmoid.inside ? weight[i] : 0;
  }
  std::string out = "quantity,mean,p95,max\n";
  auto row = [&](const char* name, const std::vector<double>& v) {
    const Stats s = stats(v);
    out += std::string(name) + "," + fmt(s.mean) + "," + fmt(s.p95) + "," + fmt(s.max) + "\n";
  };
  row("extent_de00", ext);
  row("moment_centre_de00", mc);
  row("sigmoid_centre_de00", sc);
  row("moment_boundary_de00", mb);
  row("sigmoid_boundary_de00", sb);
  out += "moment_inside_share," + fmt(total > 0 ? m_in / total : kNaN) + ",,\n";
  out += "sigmoid_inside_share," + fmt(total > 0 ? s_in / total : kNaN) + ",,\n";
  out += "unrealisable_share," + fmt(total > 0 ? unreal / total : kNaN) + ",,\n";
  return out;
}

void write_csv_outputs(const std::string& dir, const std::vector<std::array<float, 3>>& in,
                       const std::vector<ColourResult>& res, const std::string& boundary_path) {
  std::string m = "r,g,b,L,a,b_,extent_de00,moment_de00,sigmoid_de00\n";
  std::string u = "index,uplift,L,a,b_,centre_de00,depth,inside,boundary_de00\n";
  for (size_t i = 0; i < in.size(); ++i) {
    const ColourResult& r = res[i];
    m += fmt(in[i][0]) + "," + fmt(in[i][1]) + "," + fmt(in[i][2]) + ",";
    if (!r.realisable) {
      m += "nan,nan,nan,nan,nan,nan\n";
      continue;
    }
    const Vec3& c = r.volume.centre_lab;
    m += fmt(c[0]) + "," + fmt(c[1]) + "," + fmt(c[2]) + "," + fmt(r.volume.extent_de00) + "," +
         fmt(r.moment.centre_de00) + "," + fmt(r.sigmoid.centre_de00) + "\n";
    for (const auto& [name, p] : {std::pair<const char*, const UpliftPlace&>{"moment", r.moment},
                                  std::pair<const char*, const UpliftPlace&>{"sigmoid", r.sigmoid}}) {
      u += std::to_string(i) + "," + name + "," + fmt(p.lab[0]) + "," + fmt(p.lab[1]) + "," + fmt(p.lab[2]) + "," +
           fmt(p.centre_de00) + "," + fmt(p.depth) + "," + (p.inside ? "1" : "0") + "," + fmt(p.boundary_de00) +
           "\n";
    }
  }
  write_file_atomically(dir + "/mismatch.csv", m);
  write_file_atomically(dir + "/uplifts.csv", u);
  if (!boundary_path.empty()) {
    std::string b = "index,X,Y,Z\n";
    char buf[96];
    for (size_t i = 0; i < res.size(); ++i)
      for (const Vec3& p : res[i].volume.boundary) {
        std::snprintf(buf, sizeof buf, "%zu,%.9g,%.9g,%.9g\n", i, p[0], p[1], p[2]);
        b += buf;
      }
    write_file_atomically(boundary_path, b);
  }
}

// --texture: every pixel's colour; each distinct RGB computed once.
// Maps over an image: `img.rgb` linear RGB of the space; mask (empty: all)
// marks the pixels that hold a surface (others are left black).
void run_texture(const Job& job, const render::LinearImage& img, const std::vector<unsigned char>& mask,
                 const std::string& path, const std::string& dir, double de_scale) {
  // de_scale 0: automatic (below).
  const size_t npx = size_t(img.width) * size_t(img.height);
  auto covered = [&](size_t p) { return mask.empty() || mask[p] != 0; };
  std::map<std::array<uint32_t, 3>, uint32_t> index;
  std::vector<std::array<float, 3>> colours;
  std::vector<uint32_t> pixel_colour(npx);
  for (size_t p = 0; p < npx; ++p) {
    if (!covered(p)) {
      pixel_colour[p] = UINT32_MAX;
      continue;
    }
    std::array<uint32_t, 3> key;
    std::array<float, 3> v;
    for (int k = 0; k < 3; ++k) {
      v[size_t(k)] = std::clamp(img.rgb[3 * p + size_t(k)], 0.0f, 1.0f);
      std::memcpy(&key[size_t(k)], &v[size_t(k)], 4);
    }
    auto [it, fresh] = index.emplace(key, uint32_t(colours.size()));
    if (fresh) colours.push_back(v);
    pixel_colour[p] = it->second;
  }
  // Sorted by the map's key order, colours are numbered in first-seen order:
  // the same file gives the same numbering.
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ColourResult> res = compute_all(job, colours);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> weight(colours.size(), 0.0);
  for (uint32_t c : pixel_colour)
    if (c != UINT32_MAX) weight[c] += 1;
  const std::string table = summary_table(res, weight);
  write_file_atomically(dir + "/table.csv", table);
  if (!(de_scale > 0)) {
    // Automatic: the 95th percentile of the extent, rounded up to 10.
    std::vector<double> e;
    for (const ColourResult& r : res)
      if (r.realisable) e.push_back(r.volume.extent_de00);
    de_scale = std::max(10.0, 10.0 * std::ceil(stats(e).p95 / 10.0));
  }

  // Maps (a sheet of cells at most 512 wide).
  const int step = std::max(1, (std::max(img.width, img.height) + 511) / 512);
  const int w = img.width / step, h = img.height / step;
  std::vector<float> ext(size_t(w) * h), mc(ext.size()), sc(ext.size()), mb(ext.size()), sb(ext.size());
  std::vector<unsigned char> surface(3 * ext.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t p = size_t(y) * step * img.width + size_t(x) * step, o = size_t(y) * w + x;
      if (pixel_colour[p] == UINT32_MAX) continue;  // nothing there: black
      const ColourResult& r = res[pixel_colour[p]];
      for (int k = 0; k < 3; ++k)
        surface[3 * o + size_t(k)] =
            (unsigned char)std::lround(255.0 * std::clamp(rgb_space(RgbSpaceId::SRGB).encode(colours[pixel_colour[p]][size_t(k)]), 0.0, 1.0));
      auto f = [](double v) { return std::isfinite(v) ? float(v) : 0.0f; };
      ext[o] = f(r.volume.extent_de00);
      mc[o] = f(r.moment.centre_de00);
      sc[o] = f(r.sigmoid.centre_de00);
      // Distance to the boundary: small = near the edge of what is possible;
      // outside the volume shown at the top of the scale.
      mb[o] = r.moment.inside ? f(r.moment.boundary_de00) : float(de_scale);
      sb[o] = r.sigmoid.inside ? f(r.sigmoid.boundary_de00) : float(de_scale);
    }
  std::vector<std::vector<render::SheetCell>> rows(2);
  rows[0].push_back({surface, "surface (" + job.from_illuminant().name + ")"});
  rows[0].push_back({render::colour_map(ext, de_scale), "extent"});
  rows[0].push_back({render::colour_map(mc, de_scale), "moment-centre"});
  rows[1].push_back({render::colour_map(sc, de_scale), "sigmoid-centre"});
  rows[1].push_back({render::colour_map(mb, de_scale), "moment-boundary"});
  rows[1].push_back({render::colour_map(sb, de_scale), "sigmoid-boundary"});
  render::write_sheet_png(dir + "/sheet.png", w, h, rows, {"", ""},
                          "metamer mismatch " + job.from_illuminant().name + " -> " + job.to_illuminant().name,
                          de_scale);
  std::fprintf(stderr, "%s: %dx%d, %zu distinct colours in %.1f s (%.0f us each)\n%s", path.c_str(), img.width,
               img.height, colours.size(), secs, 1e6 * secs / double(std::max<size_t>(1, colours.size())),
               table.c_str());
  std::fprintf(stderr, "wrote %s/sheet.png, %s/table.csv\n", dir.c_str(), dir.c_str());
}

}  // namespace mismatch_cmd

void add_mismatch_command(CLI::App& app) {
  using namespace mismatch_cmd;
  struct Options {
    std::string scene, res, rgb, texture, spectra, from = "D65", to = "FL11", space = "srgb", out, boundary;
    std::string moment_cube = "builtin-moment-srgb", sigmoid_cube = "builtin-sigmoid-srgb";
    std::string observer = "cie1931-2";
    int directions = 0, threads = 0, knot_step = 5;
    double de_scale = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "mismatch", "Metamer mismatch volumes: every colour a surface matching an RGB under --from can take under --to");
  sub->add_option("scene", opt->scene,
                  "a glTF scene: each pixel's surface colour (base colour factor x texture x vertex colour at the "
                  "camera ray's first hit, the albedo AOV at 1 sample per pixel)");
  sub->add_option("--res", opt->res, "scene: image size WxH (default: 640 wide, the camera's aspect)");
  sub->add_option("--rgb", opt->rgb, "a CSV with header r,g,b (linear RGB of --space): one volume per row");
  sub->add_option("--spectra", opt->spectra,
                  "a spectra CSV: one volume per measured spectrum (of its RGB under --from), with where the "
                  "spectrum's own colour and each uplift sit (DIR/measured.csv)");
  sub->add_option("--texture", opt->texture, "an image (PNG/JPEG sRGB-encoded, or EXR): maps over its pixels");
  sub->add_option("--from", opt->from, "illuminant the surface colour is seen under")->capture_default_str();
  sub->add_option("--to", opt->to, "illuminant the volume is computed under")->capture_default_str();
  sub->add_option("--observer", opt->observer,
                  "cie1931-2, cie1964-10, cie2006-2, cie2006-10 or a CSV of three sensitivities: the colour "
                  "signals of both illuminants, CIELAB and ΔE00")
      ->capture_default_str();
  sub->add_option("--space", opt->space, "RGB space of the input: srgb or wrgb")->capture_default_str();
  sub->add_option("--directions", opt->directions,
                  "support directions per volume (spherical sampling; default 128 for --rgb, 64 for --texture)")
      ->check(CLI::Range(4, 1 << 16));
  sub->add_option("--knot-step", opt->knot_step,
                  "nm between the knots of the reflectances (linear between them; 1, 2, 5 or 10)")
      ->check(CLI::IsMember({1, 2, 5, 10}))
      ->capture_default_str();
  sub->add_option("--boundary", opt->boundary, "--rgb: write the boundary points (index,X,Y,Z under --to) here");
  sub->add_option("--moment-cube", opt->moment_cube, "the moment cube whose uplift is placed")->capture_default_str();
  sub->add_option("--sigmoid-cube", opt->sigmoid_cube, "the sigmoid cube whose uplift is placed")
      ->capture_default_str();
  sub->add_option("--de-scale", opt->de_scale,
                  "--texture: top of the maps' ΔE00 colour scale (default: the extent's 95th percentile, rounded up to 10)");
  sub->add_option("--threads", opt->threads, "worker threads (0: all cores)")->capture_default_str();
  sub->add_option("-o,--output", opt->out, "output folder")->required();
  sub->callback([opt] {
    if (int(!opt->rgb.empty()) + int(!opt->texture.empty()) + int(!opt->spectra.empty()) + int(!opt->scene.empty()) != 1)
      throw Error("mismatch: give one of SCENE, --rgb, --spectra or --texture");
    if (!opt->boundary.empty() && (!opt->texture.empty() || !opt->scene.empty()))
      throw Error("--boundary: only with --rgb or --spectra");
    if (!opt->res.empty() && opt->scene.empty()) throw Error("--res: only with a scene");
    if (!(opt->de_scale >= 0) || !std::isfinite(opt->de_scale)) throw Error("--de-scale: must be > 0");
    std::unique_ptr<tbb::global_control> threads;
    if (opt->threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, opt->threads);
    const bool maps = !opt->texture.empty() || !opt->scene.empty();
    const int directions = opt->directions ? opt->directions : maps ? 64 : 128;
    const Observer obs = observer(opt->observer);
    if (obs.camera)
      std::fprintf(stderr, "prism: warning: %s is a camera: the volumes are in its RGB, and CIELAB / ΔE00 treat that RGB as XYZ\n",
                   opt->observer.c_str());
    const Job job(opt->from, opt->to, opt->space, directions, opt->knot_step, opt->moment_cube, opt->sigmoid_cube, obs);
    // Read the input before creating the folder: a bad input leaves nothing.
    std::vector<std::array<float, 3>> rows;
    if (!opt->rgb.empty()) rows = read_rgb_csv(opt->rgb);
    SpectraTable measured;
    if (!opt->spectra.empty()) {
      measured = read_spectra_csv(opt->spectra, SpectrumKind::Reflectance);
      for (size_t c = 0; c < measured.names.size(); ++c) rows.push_back(job.rgb_of(measured.spectrum(c).on_grid()));
    }
    const std::string input = opt->rgb.empty() ? opt->spectra : opt->rgb;
    render::LinearImage image;
    if (!opt->texture.empty()) image = render::read_linear_image(opt->texture);
    std::error_code ec;
    const bool created = !std::filesystem::exists(opt->out, ec);
    std::filesystem::create_directories(opt->out, ec);
    if (ec) throw Error(opt->out + ": cannot create the folder (" + ec.message() + ")");
    if (!opt->texture.empty()) {
      run_texture(job, image, {}, opt->texture, opt->out, opt->de_scale);
      return;
    }
    if (!opt->scene.empty()) {
      // The surface colours: the first-hit albedo AOV (renderer/integrator/
      // aov.h) at 1 sample per pixel, so a pixel holds one surface's colour,
      // not an edge's blend; the material AOV masks the background. The
      // beauty pass runs at depth 0 (emission only): it is not used.
      render::RenderJob rj;
      rj.scene_path = opt->scene;
      rj.output = opt->out + "/surface.exr";
      rj.png = false;
      rj.space = opt->space;
      rj.aov = "albedo,material";
      rj.settings.spp = 1;
      rj.settings.max_depth = 0;
      rj.settings.threads = opt->threads;
      rj.illuminant = opt->from;
      if (!opt->res.empty()) {
        int w = 0, h = 0;
        char tail = 0;
        if (std::sscanf(opt->res.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 16384 || h > 16384)
          throw Error("--res: expected WxH (1..16384), got '" + opt->res + "'");
        rj.settings.width = w;
        rj.settings.height = h;
        rj.given.insert("res");
      }
      rj.given.insert("spp");
      rj.given.insert("max_depth");
      render::RenderOutcome out;
      try {
        out = render::run_render_job(rj);
      } catch (...) {
        // A scene refused while loading leaves no folder behind (the
        // folder had to exist for the surface EXR).
        if (created) std::filesystem::remove(opt->out, ec);
        throw;
      }
      render::LinearImage img;
      img.width = out.aov.width;
      img.height = out.aov.height;
      img.rgb = out.aov.albedo;
      std::vector<unsigned char> mask(size_t(img.width) * size_t(img.height));
      for (size_t p = 0; p < mask.size(); ++p) mask[p] = out.aov.material[p] >= 0 ? 1 : 0;
      run_texture(job, img, mask, opt->scene, opt->out, opt->de_scale);
      std::fprintf(stderr, "wrote %s (the surface colours: albedo.R/G/B, IndexMA.X)\n", rj.output.c_str());
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ColourResult> res = compute_all(job, rows);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    size_t unreal = 0;
    for (const ColourResult& r : res) unreal += !r.realisable;
    if (unreal)
      std::fprintf(stderr, "prism: warning: %s: %zu rows are outside the object colours under %s (no reflectance in [0, 1] has them): written as nan\n",
                   input.c_str(), unreal, job.from_illuminant().name.c_str());
    write_csv_outputs(opt->out, rows, res, opt->boundary);
    if (!opt->spectra.empty()) {
      std::string m = "name,inside,depth,boundary_de00,moment_to_measured_de00,sigmoid_to_measured_de00,moment_inside\n";
      size_t inside = 0, moment_inside = 0, moment_closer = 0, n = 0;
      for (size_t c = 0; c < measured.names.size(); ++c) {
        const ColourResult& r = res[c];
        if (!r.realisable) continue;
        ++n;
        const GridSpectrum g = measured.spectrum(c).on_grid();
        const UpliftPlace p = job.place_colour(job.to().xyz(g), job.from_xyz(rows[c]), r.volume);
        const double dm = ciede2000(r.moment.lab, p.lab), ds = ciede2000(r.sigmoid.lab, p.lab);
        inside += p.inside;
        moment_inside += r.moment.inside;
        moment_closer += dm < ds;
        std::string name = measured.names[c];
        if (name.find(',') != std::string::npos || name.find('"') != std::string::npos) name = "\"" + name + "\"";
        m += name + "," + (p.inside ? "1" : "0") + "," + fmt(p.depth) + "," + fmt(p.boundary_de00) + "," + fmt(dm) +
             "," + fmt(ds) + "," + (r.moment.inside ? "1" : "0") + "\n";
      }
      write_file_atomically(opt->out + "/measured.csv", m);
      std::fprintf(stderr,
                   "%s: %zu spectra: the measured colour inside its RGB's volume for %zu; the moment uplift inside "
                   "for %zu, closer to the measured colour under %s than the sigmoid's for %zu\n",
                   opt->spectra.c_str(), n, inside, moment_inside, job.to_illuminant().name.c_str(), moment_closer);
    }
    const std::string table = summary_table(res, std::vector<double>(res.size(), 1.0));
    write_file_atomically(opt->out + "/table.csv", table);
    std::fprintf(stderr, "%zu colours, %s -> %s, %d directions, in %.2f s\n%swrote %s/mismatch.csv, %s/uplifts.csv, %s/table.csv%s%s%s\n",
                 rows.size(), job.from_illuminant().name.c_str(), job.to_illuminant().name.c_str(), directions, secs,
                 table.c_str(), opt->out.c_str(), opt->out.c_str(), opt->out.c_str(), opt->spectra.empty() ? "" : ", measured.csv",
                 opt->boundary.empty() ? "" : ", ", opt->boundary.c_str());
  });
}

}  // namespace prism::cli
