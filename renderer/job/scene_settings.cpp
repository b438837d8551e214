#include "renderer/job/scene_settings.h"

#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "renderer/film/tonemap.h"

namespace prism::render {
namespace {

using Kind = SceneSetting::Kind;

// One row per key: its JSON type, the range it accepts, and the job field
// it sets. The key is also the name job.given uses for the option.
struct Entry {
  const char* key;
  const char* option;  // the command-line option it stands for
  Kind kind;
  double lo, hi;  // numbers: accepted range (integers: whole numbers in it)
  bool integer;
  void (*apply)(RenderJob&, const SceneSetting&);
};

const Entry kTable[] = {
    {"max_depth", "--max-depth", Kind::Number, 0, 1000, true,
     [](RenderJob& j, const SceneSetting& s) { j.settings.max_depth = int(s.number); }},
    {"spp", "--spp", Kind::Number, 1, 1 << 20, true,
     [](RenderJob& j, const SceneSetting& s) { j.settings.spp = int(s.number); }},
    {"env_strength", "--env-strength", Kind::Number, 0, 1e9, false,
     [](RenderJob& j, const SceneSetting& s) {
       j.env_strength = float(s.number);
       j.force_environment = true;  // as the option does
     }},
    {"environment", "--no-env", Kind::Boolean, 0, 0, false,
     [](RenderJob& j, const SceneSetting& s) { j.environment = s.boolean; }},
    {"exposure", "--exposure", Kind::Number, -64, 64, false,
     [](RenderJob& j, const SceneSetting& s) { j.exposure = float(s.number); }},
    {"exposure_fixed", "--exposure-fixed", Kind::Boolean, 0, 0, false,
     [](RenderJob& j, const SceneSetting& s) { j.exposure_fixed = s.boolean; }},
    {"tonemap", "--tonemap", Kind::Text, 0, 0, false,
     [](RenderJob& j, const SceneSetting& s) {
       parse_tone_curve(s.text);
       j.tonemap = s.text;
     }},
};

const char* kind_name(Kind k) {
  return k == Kind::Number ? "a number" : k == Kind::Boolean ? "true or false" : "a string";
}

std::string value_text(const SceneSetting& s) {
  if (s.kind == Kind::Boolean) return s.boolean ? "true" : "false";
  if (s.kind == Kind::Text) return s.text;
  char b[32];
  std::snprintf(b, sizeof b, "%g", s.number);
  return b;
}

}  // namespace

std::string scene_setting_keys() {
  std::string out;
  for (const Entry& e : kTable) out += (out.empty() ? "" : ", ") + std::string(e.key);
  return out;
}

std::string apply_scene_settings(RenderJob& job, Scene& scene) {
  std::string applied;
  for (const SceneSetting& s : scene.info.render_settings) {
    const Entry* entry = nullptr;
    for (const Entry& e : kTable)
      if (s.key == e.key) entry = &e;
    const std::string what = scene.source + ": " + s.where + " \"prism:render\": " + s.key;
    if (!entry) {
      scene.warnings.push_back(what + ": unknown setting, ignored (known: " + scene_setting_keys() + ")");
      continue;
    }
    if (s.kind != entry->kind) throw Error(what + ": must be " + kind_name(entry->kind));
    if (s.kind == Kind::Number &&
        (!std::isfinite(s.number) || s.number < entry->lo || s.number > entry->hi ||
         (entry->integer && s.number != std::floor(s.number)))) {
      char range[96];
      std::snprintf(range, sizeof range, "must be %s in [%g, %g]", entry->integer ? "a whole number" : "a number",
                    entry->lo, entry->hi);
      throw Error(what + ": " + range);
    }
    if (job.given.count(entry->key)) continue;  // the command line wins
    try {
      entry->apply(job, s);
    } catch (const Error& e) {
      throw Error(what + ": " + e.what());
    }
    applied += (applied.empty() ? "" : ", ") + std::string(entry->key) + "=" + value_text(s);
  }
  return applied;
}

}  // namespace prism::render
