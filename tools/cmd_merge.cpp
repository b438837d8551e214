// prism merge PART.exr... -o OUT.exr: the partial renders of one image
// (`prism render --samples A:B`) added into the image a single
// `prism render --spp N` writes, bit for bit. Parts must agree on scene
// bytes, image options and seed, and their sample ranges must tile
// [0, N) without gaps or overlaps; any other set is refused naming the
// offending files.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "renderer/film/partial_exr.h"
#include "renderer/job/render_job.h"
#include "renderer/job/render_options.h"
#include "tools/commands.h"
#include "common/error.h"

namespace prism::cli {
namespace {

// The first option whose value differs, for the refusal message.
std::string first_difference(const std::string& a, const std::string& b) {
  // Fields given only when set (render_options.cpp) may be absent from one list.
  auto next = [](const std::string& s, size_t& i) {
    if (i >= s.size()) return std::string("(absent)");
    const size_t e = std::min(s.find(';', i), s.size());
    std::string f = "'" + s.substr(i, e - i) + "'";
    i = e + 1;
    return f;
  };
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const std::string fa = next(a, i), fb = next(b, j);
    if (fa != fb) return fa + " vs " + fb;
  }
  return "the option lists differ";
}

}  // namespace

void add_merge_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> parts;
    std::string output;
    bool no_png = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("merge", "Merge partial renders (render --samples A:B) into the final image");
  sub->add_option("parts", opt->parts, "partial EXRs of one image")->required();
  sub->add_option("-o,--output", opt->output, "the merged OpenEXR (a .png preview beside it)")->required();
  sub->add_flag("--no-png", opt->no_png, "do not write the PNG preview");
  sub->callback([opt] {
    const auto t0 = std::chrono::steady_clock::now();
    // Headers first: a set that does not belong together is refused before
    // any pixel is read.
    std::vector<render::PartialHeader> headers;
    for (const std::string& p : opt->parts) headers.push_back(render::read_partial_header(p));
    std::vector<size_t> order(headers.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    const render::PartialHeader& h0 = headers[0];
    for (size_t i = 1; i < headers.size(); ++i) {
      const render::PartialHeader& h = headers[i];
      const std::string pair = opt->parts[i] + " and " + opt->parts[0];
      if (h.scene_hash != h0.scene_hash) throw Error(pair + " are renders of different scenes (scene hashes differ)");
      if (h.seed != h0.seed)
        throw Error(pair + " use different seeds (" + std::to_string(h.seed) + ", " + std::to_string(h0.seed) + ")");
      if (h.options_hash != h0.options_hash || h.options != h0.options)
        throw Error(pair + " were rendered with different options: " + first_difference(h.options, h0.options));
      if (h.width != h0.width || h.height != h0.height || h.spp != h0.spp)
        throw Error(pair + " differ in resolution or spp");
      if (!h.build.empty() && !h0.build.empty() && h.build != h0.build)
        std::fprintf(stderr,
                     "prism merge: warning: %s come from prism builds for different instruction sets (%s, %s): the "
                     "merged image is a correct render, but not bitwise the one a single build renders\n",
                     pair.c_str(), h.build.c_str(), h0.build.c_str());
    }
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return headers[a].first < headers[b].first; });
    int next = 0;
    for (size_t k : order) {
      const render::PartialHeader& h = headers[k];
      if (h.first > next)
        throw Error(opt->parts[k] + ": samples " + std::to_string(next) + ":" + std::to_string(h.first) +
                    " are missing (no part covers them)");
      if (h.first < next)
        throw Error(opt->parts[k] + ": samples " + std::to_string(h.first) + ":" + std::to_string(std::min(next, h.end)) +
                    " overlap another part");
      next = h.end;
    }
    if (next != h0.spp)
      throw Error("samples " + std::to_string(next) + ":" + std::to_string(h0.spp) + " of " + std::to_string(h0.spp) +
                  " are missing (no part covers them)");
    // Exact integer sums: the order of addition does not matter, so the
    // parts are read by several threads, band by band.
    const render::Film film = render::merge_partials(opt->parts, int(std::max(1u, std::thread::hardware_concurrency())));
    const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    render::RenderJob job = render::job_from_image_options(h0.options);
    job.output = opt->output;
    if (opt->no_png) job.png = false;
    const std::string written = render::write_film_outputs(job, film, h0.spp, nullptr, nullptr, h0.key_mask);
    std::fprintf(stderr, "prism: merged %zu parts (%d spp, %dx%d) in %.2f s (reading and adding %.2f s) -> %s\n",
                 headers.size(), h0.spp, film.width, film.height,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), read_seconds,
                 written.c_str());
  });
}

}  // namespace prism::cli
