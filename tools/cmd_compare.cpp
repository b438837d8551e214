// prism compare SCENE --illuminant D65,FL11,HP2 --channels truth,moment,sigmoid[,CUBE...] -o DIR
// Side-by-side renders of uplift channels under several illuminants, with
// CIEDE2000 maps against a reference channel and a table (paper Fig. 1, 6).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "renderer/gltf/loader.h"
#include "renderer/film/image_io.h"
#include "renderer/scene/measured_materials.h"
#include "renderer/job/compare_job.h"
#include "renderer/film/spectral_exr.h"
#include "tools/commands.h"
#include "tools/compare_html.h"
#include "tools/compare_sheet.h"
#include "tools/spectrum_plot.h"
#include "uplift/evaluation.h"
#include "uplift/uplifter.h"
#include "common/error.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

namespace prism::cli {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t c = s.find(',', start);
    std::string item = s.substr(start, c == std::string::npos ? std::string::npos : c - start);
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

std::string file_label(const std::string& s) { return std::filesystem::path(s).filename().string(); }

XyzImage image_of(const render::Film& f) { return {f.width, f.height, f.xyz}; }

// The spectra panel of the HTML report: per measured material of `scene`
// (glTF extras "prism:reflectance"), its measured reflectance against each
// uplift channel's uplift of the material's base colour factor (the data of
// `prism eval --plot`). Empty when the scene has no measured materials.
std::string spectra_svg(const std::string& scene_path, bool allow_outside, const std::string& space_name,
                        const std::vector<render::ChannelSpec>& channels) {
  const render::MeasuredMaterials mm = render::load_measured_materials(scene_path, allow_outside);
  if (mm.spectra.empty()) return "";
  render::LoadOptions lo;
  lo.allow_outside_uris = allow_outside;
  lo.space = &rgb_space(space_name);
  const render::Scene scene = render::load_gltf(scene_path, lo);
  static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::vector<PlotCurve> legend = {{"measured", "#000000", false}};
  std::vector<std::unique_ptr<Uplifter>> ups;
  for (const auto& c : channels) {
    if (c.truth) continue;
    ups.push_back(load_uplifter(c.cube, Interpolation::Spectra));
    legend.push_back({"uplift: " + c.name, colours[(legend.size() - 1) % 6], false});
  }
  std::vector<PlotPanel> panels;
  for (size_t m = 0; m < mm.spectrum_of_material.size() && m < scene.materials.size(); ++m) {
    const int k = mm.spectrum_of_material[m];
    if (k < 0) continue;
    PlotPanel p;
    p.title = scene.materials[m].name.empty() ? "material " + std::to_string(m) : scene.materials[m].name;
    GridSpectrum measured{};
    for (int i = 0; i < kGridCount; ++i) measured[size_t(i)] = mm.spectra[size_t(k)][size_t(i)];
    p.curves.push_back(measured);
    const float* bc = scene.materials[m].base_color;
    for (const auto& up : ups) p.curves.push_back(uplift_on_grid(*up, Vec3{bc[0], bc[1], bc[2]}));
    panels.push_back(std::move(p));
  }
  return spectrum_sheet_svg(legend, panels);
}

}  // namespace

void add_compare_command(CLI::App& app) {
  struct Options {
    std::string scene, truth_scene, illuminants = "D65,FL11,HP2", channels = "truth,moment,sigmoid", output;
    std::string reference, res = "320x240", space = "srgb", variant;
    int spp = 64, max_depth = 5, camera = -1;
    unsigned seed = 0;
    double max_de = 3.0, exposure = 0;
    bool no_white_balance = false, allow_outside = false, html = false;
    std::string spectral;
    double max_film_mb = 2048;
    // Lighting, as for `prism render` (issue 14).
    std::string env_map, light_sampler = "bvh";
    float env_strength = 1, env_rotate = 0;
    bool env_hidden = false, no_env = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Render channels (truth / moment / sigmoid / cube files) under several illuminants in one pass, "
                 "with ΔE00 maps, a contact sheet and a table");
  sub->add_option("scene", opt->scene, "glTF scene")->required();
  sub->add_option("-o,--output", opt->output, "output folder (sheet.png, table.csv, table.json, EXRs)")->required();
  sub->add_option("--illuminant,-i", opt->illuminants, "comma-separated illuminants (rows)")->capture_default_str();
  sub->add_option("--channels", opt->channels,
                  "comma-separated: truth, moment, sigmoid, or cube files / builtin names (columns)")
      ->capture_default_str();
  sub->add_option("--truth", opt->truth_scene,
                  "render the truth channel from this scene (same geometry and camera, measured materials)");
  sub->add_option("--reference", opt->reference, "channel the ΔE maps compare against (default: truth, else the first)");
  sub->add_option("--max-de", opt->max_de, "ΔE00 at the top of the colour scale")->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  sub->add_option("--spp", opt->spp, "samples per pixel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  sub->add_option("--res", opt->res, "resolution WxH of each image")->capture_default_str();
  sub->add_option("--max-depth", opt->max_depth, "maximum bounces")->check(CLI::Range(0, 1000))->capture_default_str();
  sub->add_option("--seed", opt->seed, "random seed")->capture_default_str();
  sub->add_option("--camera", opt->camera, "glTF camera index");
  CLI::Option* env_opt = sub->add_option("--env-strength", opt->env_strength,
                                         "luminance of the uniform environment (on by default only without lamps), "
                                         "or the multiplier of --env-map")
                              ->capture_default_str();
  sub->add_flag("--no-env", opt->no_env, "no environment light");
  sub->add_option("--env-map", opt->env_map, "equirectangular environment map (.exr or .hdr), as for render");
  sub->add_option("--env-rotate", opt->env_rotate, "rotation of the environment map about the up axis in degrees");
  sub->add_flag("--env-hidden", opt->env_hidden, "the environment lights the scene but camera rays see black");
  sub->add_option("--light-sampler", opt->light_sampler, "many-light selection: bvh | power")->capture_default_str();
  sub->add_option("--space", opt->space, "RGB space of the scene: srgb | wrgb")
      ->check(CLI::IsMember({"srgb", "wrgb"}))->capture_default_str();
  sub->add_option("--exposure", opt->exposure, "exposure of the sheet's images in stops")->capture_default_str();
  sub->add_flag("--no-white-balance", opt->no_white_balance, "show the images without per-illuminant white balance");
  sub->add_option("--variant", opt->variant, "KHR_materials_variants variant to apply, by name");
  sub->add_flag("--allow-outside-uris", opt->allow_outside, "let the scene reference files outside its folder");
  sub->add_option("--spectral", opt->spectral,
                  "LO:HI:STEP (nm): also write each channel x illuminant's binned spectral radiance into its EXR "
                  "(S0.<nm>nm channels, OpenEXR spectral layout of Fichet et al. 2021)");
  sub->add_option("--max-film-memory", opt->max_film_mb, "limit in MB for all spectral films together")
      ->capture_default_str();
  sub->add_flag("--html", opt->html,
                "also write DIR/index.html: one self-contained page with the grid, pixel readout, flip/swipe, "
                "sortable table and (for measured materials) spectra");
  sub->callback([opt, env_opt] {
    const std::vector<std::string> ils = split_illuminant_list(opt->illuminants);
    const std::vector<std::string> names = split(opt->channels);
    if (ils.empty()) throw Error("--illuminant: empty list");
    if (names.empty()) throw Error("--channels: empty list");
    for (const std::string& n : ils) illuminant(n);  // fail early on a bad name
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(opt->res.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 1 || h < 1 || w > 16384 || h > 16384)
      throw Error("--res: '" + opt->res + "' is not WxH (1..16384)");
    const std::string sigmoid_cube = opt->space == "wrgb" ? "builtin-sigmoid-wrgb" : "builtin-sigmoid-srgb";
    std::vector<render::ChannelSpec> channels;
    for (const std::string& n : names) {
      render::ChannelSpec c;
      c.name = n;
      if (n == "truth") {
        c.truth = true;
        c.cube = "builtin-moment-srgb";  // for RGB materials without a measured spectrum
      } else if (n == "moment") {
        if (opt->space == "wrgb") throw Error("--channels: there is no built-in wRGB moment cube; give a cube file");
        c.cube = "builtin-moment-srgb";
      } else if (n == "sigmoid") {
        c.cube = sigmoid_cube;
      } else {
        c.cube = n;
        c.name = file_label(n);
      }
      channels.push_back(c);
    }
    std::string reference = opt->reference;
    if (reference.empty()) reference = std::find(names.begin(), names.end(), "truth") != names.end() ? "truth" : channels[0].name;
    size_t ref = channels.size();
    for (size_t i = 0; i < channels.size(); ++i)
      if (channels[i].name == reference) ref = i;
    if (ref == channels.size()) throw Error("--reference: '" + reference + "' is not one of the channels");

    std::error_code ec;
    std::filesystem::create_directories(opt->output, ec);
    if (ec) throw Error(opt->output + ": cannot create the folder (" + ec.message() + ")");

    render::CompareJob job;
    job.base.scene_path = opt->scene;
    job.base.camera = opt->camera;
    job.base.allow_outside_uris = opt->allow_outside;
    job.base.variant = opt->variant;
    job.base.space = opt->space;
    job.base.settings.width = w;
    job.base.settings.height = h;
    job.base.settings.spp = opt->spp;
    job.base.settings.max_depth = opt->max_depth;
    job.base.settings.seed = opt->seed;
    job.base.spectral = opt->spectral;
    job.base.max_film_mb = opt->max_film_mb;
    job.base.environment = !opt->no_env;
    job.base.force_environment = env_opt->count() > 0;
    job.base.env_strength = opt->env_strength;
    job.base.env_map = opt->env_map;
    job.base.env_rotate = opt->env_rotate;
    job.base.env_hidden = opt->env_hidden;
    job.base.light_sampler = opt->light_sampler;
    if (!opt->spectral.empty()) render::SpectralBins::parse(opt->spectral);  // fail before rendering
    job.illuminants = ils;
    // The truth channel may come from its own scene (same geometry and
    // camera, same seed: the same paths, so differences show uplift).
    std::vector<render::ChannelSpec> main_channels, truth_channels;
    for (const auto& c : channels) (c.truth && !opt->truth_scene.empty() ? truth_channels : main_channels).push_back(c);
    std::vector<render::Film> films(channels.size() * ils.size());
    std::vector<render::SpectralFilm> spectra(opt->spectral.empty() ? 0 : films.size());
    std::vector<Vec3> whites;
    double seconds = 0;
    auto place = [&](const render::CompareResult& r, const std::vector<render::ChannelSpec>& subset) {
      for (size_t s = 0; s < subset.size(); ++s) {
        size_t c = 0;
        while (channels[c].name != subset[s].name) ++c;
        for (size_t i = 0; i < ils.size(); ++i) {
          films[c * ils.size() + i] = r.films[s * ils.size() + i];
          if (!spectra.empty()) spectra[c * ils.size() + i] = r.spectral[s * ils.size() + i];
        }
      }
      whites = r.illuminant_white;
      seconds += r.seconds;
    };
    if (!main_channels.empty()) {
      job.channels = main_channels;
      place(render::run_compare_job(job), main_channels);
    }
    if (!truth_channels.empty()) {
      job.base.scene_path = opt->truth_scene;
      job.channels = truth_channels;
      const render::CompareResult r = render::run_compare_job(job);
      if (r.width != w || r.height != h) throw Error(opt->truth_scene + ": renders at a different size");
      place(r, truth_channels);
    }

    // Outputs: one EXR per channel x illuminant (linear sRGB primaries, not
    // white balanced), the sheet, the table.
    const Mat3 to_srgb = rgb_space(RgbSpaceId::SRGB).xyz_to_rgb;
    for (size_t c = 0; c < channels.size(); ++c)
      for (size_t i = 0; i < ils.size(); ++i) {
        const render::Film& f = films[c * ils.size() + i];
        std::vector<float> rgb(f.xyz.size());
        for (size_t p = 0; p < f.xyz.size(); p += 3) {
          const Vec3 v = to_srgb * Vec3{f.xyz[p], f.xyz[p + 1], f.xyz[p + 2]};
          for (int k = 0; k < 3; ++k) rgb[p + k] = static_cast<float>(v[k]);
        }
        const std::string exr = opt->output + "/" + channels[c].name + "-" + file_label(ils[i]) + ".exr";
        if (spectra.empty()) {
          render::write_exr(exr, w, h, rgb, render::srgb_chromaticities(), /*half=*/true);
        } else {
          render::ExrOutput out;
          out.width = w, out.height = h;
          out.has_chromaticities = true;
          out.chromaticities = render::srgb_chromaticities();
          for (int k = 0; k < 3; ++k) out.channels.push_back({std::string(1, "RGB"[k]), rgb.data() + k, 3, true});
          render::add_spectral_layout(out, spectra[c * ils.size() + i]);
          render::write_exr_channels(exr, out);
        }
      }
    HtmlReport report;
    report.title = file_label(opt->scene) + (opt->no_white_balance ? "" : " (white balanced per illuminant)");
    report.reference = reference;
    report.width = w, report.height = h, report.max_de = opt->max_de;
    for (const auto& c : channels) report.channels.push_back(c.name);
    for (const auto& n : ils) report.illuminants.push_back(file_label(n));
    report.srgb.resize(channels.size() * ils.size());
    report.de.resize(channels.size() * ils.size());
    std::vector<std::vector<SheetCell>> rows;
    std::vector<std::string> row_labels;
    std::string csv = "channel,illuminant,mean_de00,p95_de00,max_de00\n";
    std::string json = "{\"reference\": \"" + reference + "\", \"max_de\": " + std::to_string(opt->max_de) + ", \"rows\": [\n";
    bool first = true;
    std::printf("%-24s %-12s %10s %10s %10s   (ΔE00 against %s)\n", "channel", "illuminant", "mean", "p95", "max",
                reference.c_str());
    const double scale = std::pow(2.0, opt->exposure);
    for (size_t i = 0; i < ils.size(); ++i) {
      const Vec3& white = whites[i];
      std::vector<SheetCell> row;
      for (size_t c = 0; c < channels.size(); ++c) {
        row.push_back({display_srgb(image_of(films[c * ils.size() + i]), white, !opt->no_white_balance, scale),
                       channels[c].name});
        if (opt->html) report.srgb[i * channels.size() + c] = row.back().rgb;
      }
      for (size_t c = 0; c < channels.size(); ++c) {
        if (c == ref) continue;
        const std::vector<float> de =
            delta_e_map(image_of(films[ref * ils.size() + i]), image_of(films[c * ils.size() + i]), white);
        const DeltaEStats s = delta_e_stats(de);
        if (opt->html) {
          report.de[i * channels.size() + c] = de;
          report.rows.push_back({channels[c].name, file_label(ils[i]), s.mean, s.p95, s.max});
        }
        row.push_back({colour_map(de, opt->max_de), "dE " + channels[c].name});
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%.6f,%.6f,%.6f\n", channels[c].name.c_str(), ils[i].c_str(), s.mean,
                      s.p95, s.max);
        csv += line;
        std::snprintf(line, sizeof line,
                      "%s  {\"channel\": \"%s\", \"illuminant\": \"%s\", \"mean_de00\": %.6f, \"p95_de00\": %.6f, "
                      "\"max_de00\": %.6f}",
                      first ? "" : ",\n", channels[c].name.c_str(), ils[i].c_str(), s.mean, s.p95, s.max);
        json += line;
        first = false;
        std::printf("%-24s %-12s %10.4f %10.4f %10.4f\n", channels[c].name.c_str(), ils[i].c_str(), s.mean, s.p95,
                    s.max);
      }
      rows.push_back(std::move(row));
      row_labels.push_back(file_label(ils[i]));
    }
    json += "\n]}\n";
    write_file_atomically(opt->output + "/table.csv", csv);
    write_file_atomically(opt->output + "/table.json", json);
    write_sheet_png(opt->output + "/sheet.png", w, h, rows, row_labels,
                    file_label(opt->scene) + (opt->no_white_balance ? "" : " (white balanced per illuminant)"),
                    opt->max_de);
    if (opt->html) {
      report.spectra_svg =
          spectra_svg(opt->truth_scene.empty() ? opt->scene : opt->truth_scene, opt->allow_outside, opt->space, channels);
      const std::string page = compare_html(report);
      write_file_atomically(opt->output + "/index.html", page);
      std::printf("wrote %s/index.html (%.2f MB)\n", opt->output.c_str(), double(page.size()) / 1048576.0);
    }
    std::printf("rendered %zu channels x %zu illuminants in %.2f s -> %s/sheet.png, table.csv, table.json\n",
                channels.size(), ils.size(), seconds, opt->output.c_str());
  });
}

}  // namespace prism::cli
