#pragma once
// The options `prism render` and `prism compare` share (README, "Options
// shared by subcommands"): one name, one meaning, one default each,
// registered here once. Renamed options keep their old spelling as a
// hidden alias that prints one deprecation warning.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "renderer/job/render_job.h"

namespace prism::cli {

struct SharedRenderOptions {
  std::string res = "640x360", yfov;
  float fov_degrees = 0;
  bool no_env = false;
  CLI::App* sub = nullptr;
};

// Registers the shared options on `sub`, writing into `job` (which must
// outlive the parse).
std::shared_ptr<SharedRenderOptions> add_shared_render_options(CLI::App* sub, render::RenderJob& job);

// After parsing: --res, --yfov / --fov, the environment flags and
// job.given (which options the command line set, so the scene's own
// settings fill only the others). Throws prism::Error.
void apply_shared_render_options(const SharedRenderOptions& o, render::RenderJob& job);

// --old as a hidden alias of --new: sets the same variable and prints
// "prism: warning: --old is deprecated, use --new" once.
template <class T>
void add_deprecated_alias(CLI::App* sub, const std::string& old_name, const std::string& new_name, T& variable) {
  sub->add_option(old_name, variable)->group("")->each([old_name, new_name](const std::string&) {
    static bool warned = false;
    if (!warned) std::fprintf(stderr, "prism: warning: %s is deprecated, use %s\n", old_name.c_str(), new_name.c_str());
    warned = true;
  });
}

// "40deg", "40°", "0.7rad" or "0.7" (radians): a vertical field of view in
// radians; prism::Error naming `option` otherwise.
float parse_angle(const std::string& option, const std::string& text);

}  // namespace prism::cli
