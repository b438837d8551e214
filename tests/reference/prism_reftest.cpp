// prism_reftest: low-spp reference tests through the real `prism render`.
//
//   prism_reftest make  --prism P --dir D [CASE...]      references -> D/refs/CASE.exr
//   prism_reftest check --prism P --dir D CASE [options]  render N seeds, compare, exit 0 iff as expected
//   prism_reftest calibrate --prism P --dir D CASE --trials T [--seed-base B]
//                                                         p-values over T disjoint seed sets
//   prism_reftest analytic --prism P --dir D [--spp N] [--bite F]... [--light X,Y,Z]
//                                                         plane_point against its closed form
//
// D holds cases.txt (settings, then one line per case: name, scene, prism
// render options) and scenes/.
//
// References (`make`): K = @reference-seeds renders of @reference-spp / K
// samples each (64 x 64 = 4096 spp); the EXR holds their mean (R, G, B) and
// the per-sample variance of each channel (VR, VG, VB), half floats, ZIP.
//
// `check` renders the case N = @seeds times (seeds seed_base .. +N-1, @spp
// samples each, N·spp <= 16). Per pixel, the N estimates give the mean m_i
// and the 3x3 per-sample covariance S_i = spp·Cov_i; each channel's variance
// is floored by the reference's (16 samples miss rare paths that 4096 see;
// S_i = D S_i D, D = diag(max(1, sqrt(v_ref / v_low))), which keeps the
// low-spp correlations), plus two small floors (half-float quantisation of
// the reference, and 0.2% of the mean image level for pixels no low-spp
// sample reaches). Var(d_i) = S_i (1/(N·spp) + 1/ref_spp), d_i = m_i − ref_i:
//
//   global:  T = DᵀC⁻¹D over the whole image (D = Σd_i, C = ΣVar_i): χ²(3)
//   lumin.:  the same for the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B
//            alone: χ²(1) (most power against a scale error)
//   blocks:  the same per 8x8-pixel block; Σ_b T_b ~ χ²(3B) and max_b T_b
//            (Šidák-corrected χ²(3)): local and chromatic errors
//
// Summing before normalising keeps the statistics well behaved for skewed
// (path-traced) noise, where per-pixel z-scores with 7-df variances are
// not. The comparison fails when any of the four p-values is below alpha/4
// (@alpha = 1e-6: Bonferroni over the four). Seeds are fixed, so a verdict
// is deterministic and cannot flake; `calibrate` shows that other seed sets
// pass too (the p-values are roughly uniform, if anything conservative).
//
// Faults (--bite, post-processing of the same low-spp renders; each must FAIL):
//   scale:F          every pixel × F (a radiance scale error)
//   nocos:X,Y,Z,MAG  plane_point only: divide each pixel by the cosine at
//                    the plane point it sees (orthographic camera, light at
//                    X,Y,Z, half-size MAG): a missing cosine in light
//                    sampling, exact because that scene is direct light only
// `analytic` (plane_point only; no reference file): one render of
// @analytic-res at @analytic-spp, every pixel and channel against the
// closed form of make_scenes.py's scene, L = q · cos θ / (π r²) with q the
// RGB under D65 of the uplifted grey 0.8 (prism query, then prism
// spectrum: the colorimetry, not the transport) and the light's 1 cd of
// unit-luminance D65 (docs/conventions.md, "Units and emission"); fail if
// any |L_pixel / L − 1| > 0.5%. Each --bite (scale:F, nocos:…) must fail it,
// and so must the closed form for a light moved to --light X,Y,Z.
// Render-time changes (--render-fault):
//   swap:A,B         the case's illuminant as a CSV with the values at A nm
//                    and B nm exchanged (a swapped wavelength)
//   csv              the same CSV unchanged (control: must pass)
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <Imath/half.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace {

struct Settings {
  int width = 64, height = 64, seeds = 8, spp = 2, ref_spp = 4096, ref_seeds = 64, block = 8;
  unsigned long ref_seed = 1000003;
  double alpha = 1e-6;
  std::string data_dir;  // illuminant CSVs for swap faults
};

struct Case {
  std::string name, scene;
  std::vector<std::string> options;
  int width = 0, height = 0;  // 0: @res
};

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "prism_reftest: %s\n", msg.c_str());
  std::exit(2);
}

std::vector<std::string> split_ws(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

void read_cases(const fs::path& file, Settings& s, std::map<std::string, Case>& cases, std::vector<std::string>& order) {
  std::ifstream in(file);
  if (!in) die("cannot read " + file.string());
  std::string line;
  while (std::getline(in, line)) {
    auto w = split_ws(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0][0] == '@') {
      if (w.size() != 2) die(file.string() + ": setting needs one value: " + line);
      const std::string& k = w[0];
      const std::string& v = w[1];
      if (k == "@res") {
        if (std::sscanf(v.c_str(), "%dx%d", &s.width, &s.height) != 2) die("bad @res " + v);
      } else if (k == "@seeds") s.seeds = std::stoi(v);
      else if (k == "@spp") s.spp = std::stoi(v);
      else if (k == "@reference-spp") s.ref_spp = std::stoi(v);
      else if (k == "@reference-seed") s.ref_seed = std::stoul(v);
      else if (k == "@reference-seeds") s.ref_seeds = std::stoi(v);
      else if (k == "@block") s.block = std::stoi(v);
      else if (k == "@alpha") s.alpha = std::stod(v);
      else die(file.string() + ": unknown setting " + k);
      continue;
    }
    if (w.size() < 2) die(file.string() + ": case needs a name and a scene: " + line);
    Case c{w[0], w[1], {}};
    for (size_t i = 2; i < w.size(); ++i) {
      if (w[i] == "--res" && i + 1 < w.size()) {  // per-case image size
        if (std::sscanf(w[i + 1].c_str(), "%dx%d", &c.width, &c.height) != 2) die("bad --res in " + line);
        ++i;
      } else {
        c.options.push_back(w[i]);
      }
    }
    order.push_back(c.name);
    cases[c.name] = c;
  }
  if (s.seeds < 2) die("@seeds must be >= 2");
  if (s.seeds * s.spp > 16) die("low-spp renders must total <= 16 spp");
}

// Runs a program; quiet: its stderr goes to /dev/null (its stdout always does).
int run(const std::vector<std::string>& args, bool quiet = false) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  if (quiet) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid;
  const int err = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) die("cannot run " + args[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) die("waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<float> var;  // references only: per-sample variance of R, G, B
};

Image read_exr(const std::string& path) {
  Image im;
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    im.width = dw.max.x - dw.min.x + 1;
    im.height = dw.max.y - dw.min.y + 1;
    const size_t n = size_t(im.width) * im.height * 3;
    im.rgb.assign(n, 0.0f);
    const bool has_var = file.header().channels().findChannel("VR") != nullptr;
    if (has_var) im.var.assign(n, 0.0f);
    Imf::FrameBuffer fb;
    const size_t xs = 3 * sizeof(float), ys = xs * im.width, shift = dw.min.x * xs + dw.min.y * ys;
    const char* names[3] = {"R", "G", "B"};
    const char* vnames[3] = {"VR", "VG", "VB"};
    for (int c = 0; c < 3; ++c) {
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(im.rgb.data() + c) - shift, xs, ys));
      if (has_var)
        fb.insert(vnames[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(im.var.data() + c) - shift, xs, ys));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    die(path + ": " + e.what());
  }
  return im;
}

// A reference: R, G, B (the mean) and VR, VG, VB (per-sample variance),
// half floats, ZIP.
void write_reference(const std::string& path, const Image& im) {
  try {
    Imf::Header header(im.width, im.height);
    const char* names[6] = {"R", "G", "B", "VR", "VG", "VB"};
    for (const char* n : names) header.channels().insert(n, Imf::Channel(Imf::HALF));
    header.compression() = Imf::ZIP_COMPRESSION;
    const size_t n = size_t(im.width) * im.height;
    std::vector<Imath::half> h(n * 6);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        h[i * 6 + c] = Imath::half(std::clamp(im.rgb[i * 3 + c], -65504.0f, 65504.0f));
        h[i * 6 + 3 + c] = Imath::half(std::clamp(im.var[i * 3 + c], 0.0f, 65504.0f));
      }
    Imf::FrameBuffer fb;
    const size_t xs = 6 * sizeof(Imath::half), ys = xs * im.width;
    for (int c = 0; c < 6; ++c)
      fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data() + c), xs, ys));
    const std::string tmp = path + ".tmp";
    {
      Imf::OutputFile file(tmp.c_str(), header);
      file.setFrameBuffer(fb);
      file.writePixels(im.height);
    }
    fs::rename(tmp, path);
  } catch (const std::exception& e) {
    die(path + ": " + e.what());
  }
}

// --- statistics -----------------------------------------------------------
using Mat3 = std::array<double, 9>;
using V3 = std::array<double, 3>;

// Regularised incomplete gamma Q(a, x) (Numerical Recipes gammq).
double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double gln = std::lgamma(a);
  if (x < a + 1) {
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 1000; ++n) {
      ap += 1;
      del *= x / ap;
      sum += del;
      if (std::fabs(del) < std::fabs(sum) * 1e-15) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(-x + a * std::log(x) - gln));
  }
  double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::fabs(c) < 1e-300) c = 1e-300;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - gln) * h;
}
double chi2_sf(double x, double k) { return gamma_q(k / 2, x / 2); }

// dᵀ C⁻¹ d for a symmetric positive (semi)definite C; channels with no
// variance at all (black everywhere) are dropped.
double mahalanobis(const V3& d, const Mat3& C, int& dof) {
  // Cholesky with pivot dropping.
  double L[9] = {0};
  bool used[3] = {false, false, false};
  double maxdiag = std::max({C[0], C[4], C[8]});
  if (!(maxdiag > 0)) {
    dof = 0;
    return 0;
  }
  double y[3] = {0, 0, 0}, t = 0;
  dof = 0;
  for (int i = 0; i < 3; ++i) {
    double s = C[i * 3 + i];
    for (int k = 0; k < i; ++k) s -= L[i * 3 + k] * L[i * 3 + k];
    if (s <= maxdiag * 1e-12) continue;  // degenerate direction
    used[i] = true;
    ++dof;
    L[i * 3 + i] = std::sqrt(s);
    for (int j = i + 1; j < 3; ++j) {
      double v = C[j * 3 + i];
      for (int k = 0; k < i; ++k) v -= L[j * 3 + k] * L[i * 3 + k];
      L[j * 3 + i] = v / L[i * 3 + i];
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!used[i]) continue;
    double v = d[i];
    for (int k = 0; k < i; ++k)
      if (used[k]) v -= L[i * 3 + k] * y[k];
    y[i] = v / L[i * 3 + i];
    t += y[i] * y[i];
  }
  return t;
}

struct Verdict {
  double t_global = 0, p_global = 1, t_sum = 0, p_sum = 1, t_max = 0, p_max = 1, t_w = 0, p_w = 1;
  int dof_global = 0, dof_sum = 0, dof_w = 0, worst_bx = 0, worst_by = 0;
  V3 rel{0, 0, 0};  // Σm / Σref − 1 per channel: the effect size
  bool pass = true;
};

Verdict compare(const std::vector<Image>& low, const Image& ref, const Settings& s) {
  const int W = ref.width, H = ref.height, N = int(low.size());
  const int bs = s.block, bx_n = (W + bs - 1) / bs, by_n = (H + bs - 1) / bs;
  std::vector<V3> bd(size_t(bx_n) * by_n, V3{0, 0, 0});
  std::vector<Mat3> bc(size_t(bx_n) * by_n, Mat3{});
  V3 gd{0, 0, 0}, sm{0, 0, 0}, sr{0, 0, 0};
  Mat3 gc{};
  std::vector<V3> pd(size_t(W) * H);
  std::vector<Mat3> pc(size_t(W) * H);
  // Var(low-spp mean) + Var(reference) = S·(1/(N·spp) + 1/ref_spp), S the
  // per-sample covariance.
  const double var_scale = 1.0 / (double(N) * s.spp) + 1.0 / s.ref_spp;
  // Floors on each pixel's standard deviation: half-float quantisation of
  // the reference (2^-11 relative, with margin), and 0.2% of the image's
  // mean level for pixels that only rare samples reach (a sliver of an edge
  // under pixel jitter): there all N seeds may see 0 and estimate no
  // variance at all, while the reference holds a tiny positive value.
  const double rel_floor = 1e-3;
  double level = 0;
  for (float r : ref.rgb) level += std::fabs(r);
  level /= double(ref.rgb.size());
  const double abs_floor = 2e-3 * level;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t p = (size_t(y) * W + x) * 3;
      V3 m{0, 0, 0};
      for (const Image& im : low)
        for (int c = 0; c < 3; ++c) m[c] += im.rgb[p + c];
      for (int c = 0; c < 3; ++c) m[c] /= N;
      Mat3 cov{};
      for (const Image& im : low)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) cov[a * 3 + b] += (im.rgb[p + a] - m[a]) * (im.rgb[p + b] - m[b]);
      // Per-sample covariance of the low-spp render, each channel's variance
      // floored by the reference's (4096 samples see rare paths that 16 miss):
      // S = D S_low D with D = diag(max(1, sqrt(v_ref / v_low))), which keeps
      // the low-spp correlations and stays positive semidefinite.
      for (double& v : cov) v *= double(s.spp) / (N - 1);
      if (!ref.var.empty()) {
        double dsc[3];
        for (int c = 0; c < 3; ++c) {
          const double vl = cov[c * 4], vr = ref.var[p + c];
          dsc[c] = vl > 0 ? std::max(1.0, std::sqrt(vr / vl)) : 1.0;
        }
        for (int a2 = 0; a2 < 3; ++a2)
          for (int b2 = 0; b2 < 3; ++b2) cov[a2 * 3 + b2] *= dsc[a2] * dsc[b2];
        for (int c = 0; c < 3; ++c)
          if (!(cov[c * 4] > 0)) cov[c * 4] = ref.var[p + c];  // no low-spp variance at all
      }
      for (double& v : cov) v *= var_scale;
      for (int c = 0; c < 3; ++c) {
        const double f = rel_floor * std::max(std::fabs(double(ref.rgb[p + c])), std::fabs(m[c]));
        cov[c * 4] += f * f + abs_floor * abs_floor;
      }
      const size_t b = size_t(y / bs) * bx_n + x / bs;
      pc[p / 3] = cov;
      for (int c = 0; c < 3; ++c) {
        const double d = m[c] - ref.rgb[p + c];
        pd[p / 3][c] = d;
        bd[b][c] += d;
        gd[c] += d;
        sm[c] += m[c];
        sr[c] += ref.rgb[p + c];
      }
      for (int k = 0; k < 9; ++k) {
        bc[b][k] += cov[k];
        gc[k] += cov[k];
      }
    }
  Verdict v;
  for (int c = 0; c < 3; ++c) v.rel[c] = sr[c] > 0 ? sm[c] / sr[c] - 1 : 0;
  v.t_global = mahalanobis(gd, gc, v.dof_global);
  v.p_global = v.dof_global ? chi2_sf(v.t_global, v.dof_global) : 1;
  int worst_dof = 0;
  for (int by = 0; by < by_n; ++by)
    for (int bx = 0; bx < bx_n; ++bx) {
      int dof = 0;
      const size_t b = size_t(by) * bx_n + bx;
      const double t = mahalanobis(bd[b], bc[b], dof);
      v.t_sum += t;
      v.dof_sum += dof;
      if (dof && chi2_sf(t, dof) < (worst_dof ? chi2_sf(v.t_max, worst_dof) : 2.0)) {
        v.t_max = t, worst_dof = dof, v.worst_bx = bx, v.worst_by = by;
      }
    }
  v.p_sum = v.dof_sum ? chi2_sf(v.t_sum, v.dof_sum) : 1;
  // Luminance alone (one degree of freedom): the direction a scale error
  // moves, with a lower threshold than the 3-channel statistic.
  {
    const double wy[3] = {0.2126, 0.7152, 0.0722};
    double dy = 0, vy = 0;
    for (int c = 0; c < 3; ++c) {
      dy += wy[c] * gd[c];
      for (int k = 0; k < 3; ++k) vy += wy[c] * wy[k] * gc[c * 3 + k];
    }
    v.dof_w = vy > 0;
    v.t_w = vy > 0 ? dy * dy / vy : 0;
    v.p_w = v.dof_w ? chi2_sf(v.t_w, 1) : 1;
  }
  if (worst_dof) {
    const double p1 = chi2_sf(v.t_max, worst_dof);
    // Šidák: P(min of B p-values <= p1) = 1 − (1 − p1)^B.
    v.p_max = -std::expm1(double(bx_n) * by_n * std::log1p(-std::min(p1, 1 - 1e-16)));
  }
  const double a = s.alpha / 4;
  v.pass = v.p_global >= a && v.p_w >= a && v.p_sum >= a && v.p_max >= a;
  return v;
}

void print_verdict(const std::string& label, const Verdict& v, bool expect_pass) {
  const bool ok = v.pass == expect_pass;
  std::printf("%-34s %s  (expected %s)%s\n", label.c_str(), v.pass ? "PASS" : "FAIL", expect_pass ? "pass" : "fail",
              ok ? "" : "   <-- UNEXPECTED");
  std::printf("    mean vs reference: R %+.2f%%  G %+.2f%%  B %+.2f%%\n", 100 * v.rel[0], 100 * v.rel[1], 100 * v.rel[2]);
  std::printf("    global   T = %10.2f  chi2(%d)    p = %.3g\n", v.t_global, v.dof_global, v.p_global);
  std::printf("    lumin.   T = %10.2f  chi2(%d)    p = %.3g\n", v.t_w, v.dof_w, v.p_w);
  std::printf("    blocks   T = %10.2f  chi2(%d)  p = %.3g\n", v.t_sum, v.dof_sum, v.p_sum);
  std::printf("    worst    T = %10.2f  block (%d,%d)  p = %.3g (Sidak)\n", v.t_max, v.worst_bx, v.worst_by, v.p_max);
}

// --- faults ------------------------------------------------------------------
void apply_post_fault(const std::string& fault, std::vector<Image>& imgs) {
  const auto colon = fault.find(':');
  const std::string kind = fault.substr(0, colon), arg = colon == std::string::npos ? "" : fault.substr(colon + 1);
  if (kind == "scale") {
    const double f = std::stod(arg);
    for (Image& im : imgs)
      for (float& v : im.rgb) v = float(v * f);
  } else if (kind == "nocos") {
    double lx, ly, lz, mag;
    if (std::sscanf(arg.c_str(), "%lf,%lf,%lf,%lf", &lx, &ly, &lz, &mag) != 4) die("nocos:X,Y,Z,MAG");
    for (Image& im : imgs)
      for (int py = 0; py < im.height; ++py)
        for (int px = 0; px < im.width; ++px) {
          // orthographic camera looking down -y, image up = -z (see make_scenes.py)
          const double x = mag * (-1 + 2 * (px + 0.5) / im.width), z = mag * (-1 + 2 * (py + 0.5) / im.height);
          const double dx = lx - x, dz = lz - z, r = std::sqrt(dx * dx + ly * ly + dz * dz);
          const double cosine = ly / r;
          for (int c = 0; c < 3; ++c) im.rgb[(size_t(py) * im.width + px) * 3 + c] /= float(cosine);
        }
  } else {
    die("unknown post-processing fault '" + fault + "'");
  }
}

// The case's options with its illuminant replaced by a CSV copy, values at
// wavelengths a and b exchanged (a == b: unchanged).
std::vector<std::string> illuminant_as_csv(const Case& c, const Settings& s, double a, double b, const fs::path& tmp) {
  std::vector<std::string> opts = c.options;
  size_t at = opts.size();
  for (size_t i = 0; i + 1 < opts.size(); ++i)
    if (opts[i] == "-i" || opts[i] == "--illuminant") at = i + 1;
  if (at == opts.size()) die(c.name + ": the case names no -i ILLUMINANT");
  const fs::path src = fs::path(s.data_dir) / (opts[at] + ".csv");
  std::ifstream in(src);
  if (!in) die("cannot read " + src.string());
  std::vector<std::string> lines;
  std::string line;
  int ia = -1, ib = -1;
  std::vector<std::pair<std::string, std::string>> rows;
  while (std::getline(in, line)) lines.push_back(line);
  // rows: wavelength,value
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto comma = lines[i].find(',');
    if (lines[i].empty() || lines[i][0] == '#' || comma == std::string::npos) continue;
    char* end = nullptr;
    const double w = std::strtod(lines[i].c_str(), &end);
    if (end == lines[i].c_str()) continue;  // header
    if (std::fabs(w - a) < 1e-9) ia = int(i);
    if (std::fabs(w - b) < 1e-9) ib = int(i);
  }
  if (a != b && (ia < 0 || ib < 0)) die(src.string() + ": no row at " + std::to_string(a) + " or " + std::to_string(b) + " nm");
  if (a != b && ia != ib) {
    const auto ca = lines[ia].find(','), cb = lines[ib].find(',');
    const std::string va = lines[ia].substr(ca + 1), vb = lines[ib].substr(cb + 1);
    lines[ia] = lines[ia].substr(0, ca + 1) + vb;
    lines[ib] = lines[ib].substr(0, cb + 1) + va;
  }
  const fs::path out = tmp / ("illuminant-" + opts[at] + ".csv");
  std::ofstream o(out);
  for (const auto& l : lines) o << l << '\n';
  opts[at] = out.string();
  return opts;
}

// --- commands ------------------------------------------------------------------
struct Args {
  std::string command, prism, dir, fault_render;
  std::vector<std::string> cases, bites;
  bool expect_fail = false, keep = false;
  unsigned long seed_base = 1;
  int trials = 10;
  int analytic_spp = 16384, analytic_res = 16;
  std::vector<std::array<double, 3>> moved_lights;
};

std::vector<Image> render_seeds(const Args& a, const Settings& s, const Case& c, const std::vector<std::string>& opts,
                                const fs::path& tmp, unsigned long seed_base, bool quiet = false) {
  std::vector<Image> imgs;
  for (int k = 0; k < s.seeds; ++k) {
    const std::string out = (tmp / ("seed" + std::to_string(seed_base + k) + ".exr")).string();
    std::vector<std::string> args = {a.prism, "render", (fs::path(a.dir) / "scenes" / c.scene).string(), "-o", out,
                                     "--res", std::to_string(s.width) + "x" + std::to_string(s.height),
                                     "--spp", std::to_string(s.spp), "--seed", std::to_string(seed_base + k),
                                     "--no-png"};
    args.insert(args.end(), opts.begin(), opts.end());
    if (int rc = run(args, quiet); rc != 0) die(c.name + ": prism render exited with " + std::to_string(rc));
    imgs.push_back(read_exr(out));
    if (imgs.back().width != s.width || imgs.back().height != s.height) die(out + ": wrong size");
  }
  return imgs;
}

int cmd_make(const Args& a, const Settings& s, const std::map<std::string, Case>& cases,
             const std::vector<std::string>& order) {
  const std::vector<std::string> names = a.cases.empty() ? order : a.cases;
  fs::create_directories(fs::path(a.dir) / "refs");
  const int K = s.ref_seeds, spp = s.ref_spp / K;
  if (K < 2 || spp * K != s.ref_spp) die("@reference-spp must be a multiple of @reference-seeds (>= 2)");
  for (const auto& n : names) {
    auto it = cases.find(n);
    if (it == cases.end()) die("no case '" + n + "'");
    const Case& c = it->second;
    Settings cs = s;
    if (c.width) cs.width = c.width, cs.height = c.height;
    const fs::path tmp = fs::temp_directory_path() / ("prism_refmake_" + c.name + "_" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    // K renders of spp samples (seeds ref_seed .. ref_seed + K - 1): their
    // mean is the reference, their spread its per-sample variance.
    Settings one = cs;
    one.seeds = K;
    one.spp = spp;
    std::printf("%s: %d seeds x %d spp from seed %lu: prism render scenes/%s --res %dx%d", c.name.c_str(), K, spp,
                s.ref_seed, c.scene.c_str(), cs.width, cs.height);
    for (const auto& o : c.options) std::printf(" %s", o.c_str());
    std::printf("\n");
    std::fflush(stdout);
    const std::vector<Image> imgs = render_seeds(a, one, c, c.options, tmp, s.ref_seed, true);
    Image ref;
    ref.width = cs.width, ref.height = cs.height;
    ref.rgb.assign(imgs[0].rgb.size(), 0.0f);
    ref.var.assign(imgs[0].rgb.size(), 0.0f);
    for (size_t i = 0; i < ref.rgb.size(); ++i) {
      double m = 0, q = 0;
      for (const Image& im : imgs) m += im.rgb[i];
      m /= K;
      for (const Image& im : imgs) q += (im.rgb[i] - m) * (im.rgb[i] - m);
      ref.rgb[i] = float(m);
      ref.var[i] = float(q / (K - 1) * spp);
    }
    write_reference((fs::path(a.dir) / "refs" / (c.name + ".exr")).string(), ref);
    fs::remove_all(tmp);
  }
  return 0;
}

int cmd_check(const Args& a, const Settings& s, const Case& c, bool calibrate) {
  const fs::path tmp = fs::temp_directory_path() / ("prism_reftest_" + c.name + "_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const Image ref = read_exr((fs::path(a.dir) / "refs" / (c.name + ".exr")).string());
  if (ref.width != s.width || ref.height != s.height) die(c.name + ": reference has the wrong size");
  std::vector<std::string> opts = c.options;
  std::string label = c.name;
  if (!a.fault_render.empty()) {
    double wa = 0, wb = 0;
    if (a.fault_render == "csv") {
      opts = illuminant_as_csv(c, s, 0, 0, tmp);  // a == b: unchanged
    } else if (std::sscanf(a.fault_render.c_str(), "swap:%lf,%lf", &wa, &wb) == 2) {
      opts = illuminant_as_csv(c, s, wa, wb, tmp);
    } else {
      die("unknown --render-fault '" + a.fault_render + "'");
    }
    label += " [" + a.fault_render + "]";
  }
  bool ok = true;
  if (calibrate) {
    std::printf("%s: %d disjoint seed sets of %d x %d spp\n", c.name.c_str(), a.trials, s.seeds, s.spp);
    int fails = 0;
    double min_p = 1;
    for (int t = 0; t < a.trials; ++t) {
      const unsigned long base = a.seed_base + unsigned(t * s.seeds);
      const Verdict v = compare(render_seeds(a, s, c, opts, tmp, base), ref, s);
      const double p = std::min({v.p_global, v.p_w, v.p_sum, v.p_max});
      min_p = std::min(min_p, p);
      fails += !v.pass;
      std::printf("  seeds %lu..%lu  p_global %.3g  p_lum %.3g  p_blocks %.3g  p_worst %.3g  rel %+.2f%% %+.2f%% %+.2f%%  %s\n",
                  base, base + s.seeds - 1, v.p_global, v.p_w, v.p_sum, v.p_max, 100 * v.rel[0], 100 * v.rel[1],
                  100 * v.rel[2], v.pass ? "pass" : "FAIL");
    }
    std::printf("  %d of %d seed sets failed; smallest p %.3g\n", fails, a.trials, min_p);
    ok = fails == 0;
  } else {
    std::vector<Image> low = render_seeds(a, s, c, opts, tmp, a.seed_base);
    const Verdict v = compare(low, ref, s);
    print_verdict(label, v, !a.expect_fail);
    ok = v.pass == !a.expect_fail;
    for (const auto& f : a.bites) {
      std::vector<Image> faulty = low;
      apply_post_fault(f, faulty);
      const Verdict fv = compare(faulty, ref, s);
      print_verdict(label + " + " + f, fv, false);
      ok = ok && !fv.pass;
    }
  }
  if (!a.keep) fs::remove_all(tmp);
  else std::printf("renders kept in %s\n", tmp.c_str());
  std::printf("%s\n", ok ? "OK" : "NOT OK");
  return ok ? 0 : 1;
}


// --- plane_point against its closed form -------------------------------------
// One CSV row of numbers after a header: the values of the columns named.
std::vector<double> csv_columns(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path);
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row)) die(path + ": no data row");
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    return v;
  };
  const auto h = split(header), r = split(row);
  std::vector<double> out;
  for (const auto& n : names) {
    const auto it = std::find(h.begin(), h.end(), n);
    if (it == h.end() || size_t(it - h.begin()) >= r.size()) die(path + ": no column " + n);
    out.push_back(std::stod(r[size_t(it - h.begin())]));
  }
  return out;
}

// The image against the closed form for the light at l (make_scenes.py:
// plane y = 0, orthographic camera looking down −y with image up = −z,
// half-size mag). A pixel's expected value is the mean of L over its
// footprint (box filter, uniform jitter: render_loop.cpp camera_sample), and
// ∫ cos θ / r² dA over a patch is the solid angle Ω the patch subtends at the
// light, so the pixel's value is exactly q Ω / (π A). For the rectangle
// [x1, x2] × [z1, z2] relative to the light's foot point, at height h,
// Ω = F(x2, z2) − F(x1, z2) − F(x2, z1) + F(x1, z1),
// F(x, z) = atan(x z / (h √(x² + z² + h²))).
// Compared: the largest per-pixel |Y / Y_closed − 1| of the luminance (Rec.
// 709 weights: the sRGB primaries) and per channel the mean over all pixels
// of pixel / closed form − 1. Per-pixel colour is left to the means: the
// hero wavelengths make each channel's per-sample noise ~50% here (0.5% per
// pixel would need ~10⁵ spp), while the luminance is sampled close to
// proportionally (the visible-response wavelength pdf).
struct ClosedFormError {
  double pixel_y = 0;  // largest per-pixel luminance error
  int px = 0, py = 0;
  std::array<double, 3> mean{};  // per-channel mean relative error
  double worst() const { return std::max({pixel_y, std::abs(mean[0]), std::abs(mean[1]), std::abs(mean[2])}); }
};

double solid_angle(double x1, double x2, double z1, double z2, double h) {
  auto F = [h](double x, double z) { return std::atan(x * z / (h * std::sqrt(x * x + z * z + h * h))); };
  return F(x2, z2) - F(x1, z2) - F(x2, z1) + F(x1, z1);
}

ClosedFormError closed_form_error(const Image& im, const std::array<double, 3>& q, const std::array<double, 3>& l,
                                  double mag) {
  ClosedFormError e;
  const double wy[3] = {0.2126, 0.7152, 0.0722};
  const double sx = 2 * mag / im.width, sz = 2 * mag / im.height;
  for (int py = 0; py < im.height; ++py)
    for (int px = 0; px < im.width; ++px) {
      const double x1 = -mag + px * sx - l[0], z1 = -mag + py * sz - l[2];
      const double g = solid_angle(x1, x1 + sx, z1, z1 + sz, l[1]) / (M_PI * sx * sz);  // mean of cos θ / (π r²)
      double y = 0, y_want = 0;
      for (int c = 0; c < 3; ++c) {
        const double v = im.rgb[(size_t(py) * im.width + px) * 3 + c];
        y += wy[c] * v, y_want += wy[c] * q[c] * g;
        e.mean[c] += (v / (q[c] * g) - 1) / (double(im.width) * im.height);
      }
      const double ey = std::abs(y / y_want - 1);
      if (ey > e.pixel_y) e.pixel_y = ey, e.px = px, e.py = py;
    }
  return e;
}

void print_closed_form(const char* label, const ClosedFormError& e, double limit, bool expect_pass) {
  const bool pass = e.worst() <= limit;
  std::printf("%s: luminance per pixel %.3f%% (worst at (%d, %d)); channel means %+.3f%% %+.3f%% %+.3f%%: %s\n", label,
              100 * e.pixel_y, e.px, e.py, 100 * e.mean[0], 100 * e.mean[1], 100 * e.mean[2],
              pass == expect_pass ? (pass ? "pass" : "fails (as it must)") : (pass ? "PASSES (must fail)" : "FAIL"));
}

int cmd_analytic(const Args& a) {
  const fs::path tmp = fs::temp_directory_path() / ("prism_reftest_analytic_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  // q: the grey's uplifted spectrum (builtin moment cube, 1 nm) and its RGB under D65.
  {
    std::ofstream((tmp / "grey.csv").string()) << "r,g,b\n0.8,0.8,0.8\n";
  }
  const std::string spec = (tmp / "grey_spectrum.csv").string();
  {
    // prism query writes r,g,b,<nm>... on stdout: run it through a shell-free redirect.
    std::vector<std::string> args = {a.prism, "query", "--cube", "builtin-moment-srgb", "--rgb",
                                     (tmp / "grey.csv").string(), "--wavelengths", "360:830:1"};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, spec.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) die("cannot run " + a.prism);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) die("prism query failed");
  }
  // As a spectra CSV (wavelength_nm,grey) for prism spectrum.
  std::vector<double> values;
  {
    std::ifstream in(spec);
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    std::stringstream hs(header), rs(row);
    std::string hc, rc;
    std::ofstream out((tmp / "grey_t.csv").string());
    out << "wavelength_nm,grey\n";
    for (int k = 0; std::getline(hs, hc, ',') && std::getline(rs, rc, ','); ++k)
      if (k >= 3) out << hc << "," << rc << "\n";
  }
  const std::string xyz = (tmp / "grey_xyz.csv").string();
  {
    std::vector<std::string> args = {a.prism, "spectrum", (tmp / "grey_t.csv").string(), "--illuminant", "D65", "--csv"};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, xyz.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) die("cannot run " + a.prism);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) die("prism spectrum failed");
  }
  const std::vector<double> qv = csv_columns(xyz, {"srgb_r", "srgb_g", "srgb_b"});
  const std::array<double, 3> q = {qv[0], qv[1], qv[2]};
  const int W = a.analytic_res;
  const std::string out = (tmp / "analytic.exr").string();
  if (int rc = run({a.prism, "render", (fs::path(a.dir) / "scenes" / "plane_point.gltf").string(), "-o", out, "--res",
                    std::to_string(W) + "x" + std::to_string(W), "--spp", std::to_string(a.analytic_spp), "--seed",
                    std::to_string(a.seed_base), "--no-png", "--uplift", "moment", "-i", "D65"});
      rc != 0)
    die("plane_point: prism render exited with " + std::to_string(rc));
  const Image im = read_exr(out);
  const std::array<double, 3> light = {0.3, 0.6, -0.2};  // make_scenes.py
  const double mag = 1, limit = 0.005;
  std::printf("plane_point %dx%d at %d spp, q = (%.6f, %.6f, %.6f), limit %.1f%%\n", W, W, a.analytic_spp, q[0], q[1],
              q[2], 100 * limit);
  const ClosedFormError e = closed_form_error(im, q, light, mag);
  print_closed_form("  render", e, limit, true);
  bool ok = e.worst() <= limit;
  for (const auto& f : a.bites) {
    std::vector<Image> faulty = {im};
    apply_post_fault(f, faulty);
    const ClosedFormError fe = closed_form_error(faulty[0], q, light, mag);
    print_closed_form(("  + " + f).c_str(), fe, limit, false);
    ok = ok && fe.worst() > limit;
  }
  for (const auto& l : a.moved_lights) {
    const ClosedFormError fe = closed_form_error(im, q, l, mag);
    char label[96];
    std::snprintf(label, sizeof label, "  closed form for the light at (%g, %g, %g)", l[0], l[1], l[2]);
    print_closed_form(label, fe, limit, false);
    ok = ok && fe.worst() > limit;
  }
  if (!a.keep) fs::remove_all(tmp);
  std::printf("%s\n", ok ? "OK" : "NOT OK");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  Settings s;
  if (argc < 2) die("usage: prism_reftest make|check|calibrate --prism P --dir D [CASE...] (see the source)");
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) die(k + " needs a value");
      return argv[++i];
    };
    if (k == "--prism") a.prism = value();
    else if (k == "--dir") a.dir = value();
    else if (k == "--data") s.data_dir = value();
    else if (k == "--bite") a.bites.push_back(value());
    else if (k == "--render-fault") a.fault_render = value();
    else if (k == "--expect-fail") a.expect_fail = true;
    else if (k == "--keep") a.keep = true;
    else if (k == "--seed-base") a.seed_base = std::stoul(value());
    else if (k == "--trials") a.trials = std::stoi(value());
    else if (k == "--spp") a.analytic_spp = std::stoi(value());
    else if (k == "--res") a.analytic_res = std::stoi(value());
    else if (k == "--light") {
      std::array<double, 3> l{};
      if (std::sscanf(value().c_str(), "%lf,%lf,%lf", &l[0], &l[1], &l[2]) != 3) die("--light X,Y,Z");
      a.moved_lights.push_back(l);
    }
    else if (!k.empty() && k[0] == '-') die("unknown option " + k);
    else a.cases.push_back(k);
  }
  if (a.prism.empty() || a.dir.empty()) die("--prism and --dir are required");
  std::map<std::string, Case> cases;
  std::vector<std::string> order;
  read_cases(fs::path(a.dir) / "cases.txt", s, cases, order);
  if (a.command == "make") return cmd_make(a, s, cases, order);
  if (a.command == "analytic") return cmd_analytic(a);
  if (a.command != "check" && a.command != "calibrate") die("unknown command " + a.command);
  if (a.cases.size() != 1) die(a.command + " takes one case");
  auto it = cases.find(a.cases[0]);
  if (it == cases.end()) die("no case '" + a.cases[0] + "'");
  if (it->second.width) s.width = it->second.width, s.height = it->second.height;
  return cmd_check(a, s, it->second, a.command == "calibrate");
}
