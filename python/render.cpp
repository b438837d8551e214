// Rendering from Python: prism.render parses its keyword arguments with the
// options of `prism render` (tools/render_cli.h: the same RenderJob, checks
// and messages) and runs the same job (renderer/job/render_job.h) on a
// worker thread with the GIL released (background.h); prism.compare runs
// `prism compare`'s job (renderer/job/compare_job.h). Images expose their
// films as numpy views.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <map>

#include "common/error.h"
#include "python/background.h"
#include "python/image.h"
#include "python/module.h"
#include "renderer/job/compare_job.h"
#include "renderer/job/compare_sheet.h"
#include "tools/cli_errors.h"
#include "tools/render_cli.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"

namespace prism::python {

Image make_image(const render::RenderJob& job, render::Film film, int spp) {
  Image im;
  im.job = job;
  // Pointers into the caller's frame: not kept.
  im.job.stop = nullptr, im.job.progress = nullptr, im.job.uplifter_override = nullptr;
  const Vec3 white = Colorimeter(illuminant(job.illuminant)).white();
  im.rgb = render::transform_pixels(film, render::output_matrix(&rgb_space(job.space), job.white_balance, white));
  im.film = std::move(film);
  im.spp = spp;
  im.spp_requested = job.sample_end > 0 ? job.sample_end - job.sample_begin : job.settings.spp;
  return im;
}

namespace {

// A numpy array over `data`, kept alive by `owner` (the Image): a view.
py::array_t<float> view(const py::object& owner, const float* data, std::vector<py::ssize_t> shape) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = sizeof(float);
  for (size_t i = shape.size(); i-- > 0;) strides[i] = s, s *= shape[i];
  return py::array_t<float>(shape, strides, data, owner);
}

// Parses argv with the options of `prism render`; CLI11's messages for
// unknown options or bad values become prism.Error.
cli::RenderRequest parse_render(std::vector<std::string> argv) {
  CLI::App app{"prism"};
  auto parsed = cli::add_render_options(app.add_subcommand("render"), /*output_required=*/false);
  argv.insert(argv.begin(), {"prism", "render"});
  cli::parse_as_prism(app, argv);
  cli::RenderRequest r = parsed();
  r.job.settings.progress = false;  // no bar on stderr: progress= is the callback
  r.job.handle_signals = false;     // Ctrl-C reaches Python, which stops the job (background.cpp)
  return r;
}

std::vector<std::string> render_argv(const std::string& scene, const py::kwargs& kw,
                                     const std::map<std::string, std::string>& defaults = {}) {
  // In the order `prism render SCENE [options]` takes them, so that CLI11's
  // messages (e.g. for an unknown option) read the same.
  std::vector<std::string> argv = {scene};
  const std::vector<std::string> options = kwargs_to_argv(kw, {"progress", "stop"});
  argv.insert(argv.end(), options.begin(), options.end());
  for (const auto& [k, v] : defaults)
    if (!kw.contains(k.c_str())) argv.push_back("--" + k), argv.push_back(v);
  return argv;
}

const StopToken* token_of(const py::kwargs& kw) {
  if (!kw.contains("stop") || kw["stop"].is_none()) return nullptr;
  return kw["stop"].cast<StopToken*>();
}

py::object render(const std::filesystem::path& scene, const py::kwargs& kw) {
  cli::RenderRequest req = parse_render(render_argv(scene.string(), kw));
  std::atomic<bool> stop{false};
  std::atomic<double> fraction{0};
  req.job.stop = &stop;
  req.job.progress = &fraction;
  if (req.job.output.empty())
    for (auto& f : req.frames) f.output.clear();
  std::vector<Image> images;
  BackgroundJob bj;
  bj.fraction = &fraction;
  bj.progress = kw.contains("progress") ? py::object(kw["progress"]) : py::none();
  bj.stop = &stop;
  bj.token = token_of(kw);
  bj.work = [&] {
    auto keep = [&](const render::RenderJob& job, const render::RenderOutcome& out) {
      Image im = make_image(job, out.film, out.spp);
      im.has_spectral = !job.spectral.empty();
      im.spectral = out.spectral;
      im.aov = out.aov;
      im.key_mask = out.key_mask;
      im.stopped = out.stopped;
      im.stats = out.stats;
      im.summary = out.summary;
      images.push_back(std::move(im));
    };
    if (req.frames.empty()) {
      keep(req.job, render::run_render_job(req.job));
    } else {
      render::run_render_sequence(req.job, req.frames, [&](size_t i, const render::RenderOutcome& out) {
        render::RenderJob frame = req.job;
        frame.frame_time = req.frames[i].time;
        frame.output = req.frames[i].output;
        frame.orbit = req.frames[i].orbit;
        keep(frame, out);
        images.back().label = "frame " + std::to_string(req.first_frame + int(i));
      });
    }
  };
  const bool interrupted = run_in_background(bj);
  if (interrupted && !images.empty()) images.back().interrupted = true;
  if (req.frames.empty()) return py::cast(std::move(images.at(0)));
  py::list out;
  for (Image& im : images) out.append(py::cast(std::move(im)));
  return out;
}

void save(const Image& im, const std::filesystem::path& file, const py::object& png) {
  const std::string path = file.string();
  render::RenderJob job = im.job;
  job.output = path;
  if (!png.is_none()) job.png = png.cast<bool>();
  // The checks prism render makes of -o (renderer/job/render_job.cpp).
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".exr") throw Error(path + ": the output must be an OpenEXR file (.exr)");
  const auto dir = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
    throw Error(path + ": the folder " + dir.string() + " does not exist");
  py::gil_scoped_release release;
  render::write_film_outputs(job, im.film, im.spp, im.has_spectral ? &im.spectral : nullptr,
                             im.aov.set.any() ? &im.aov : nullptr, im.key_mask);
}

py::dict aov_dict(const py::object& self) {
  const Image& im = self.cast<const Image&>();
  const py::ssize_t h = im.film.height, w = im.film.width;
  const render::AovImages& a = im.aov;
  py::dict d;
  auto add = [&](const char* name, bool on, const std::vector<float>& v, int c) {
    if (!on || v.empty()) return;
    d[name] = c == 1 ? view(self, v.data(), {h, w}) : view(self, v.data(), {h, w, c});
  };
  add("albedo", a.set.albedo, a.albedo, 3);
  add("normal", a.set.normal, a.normal, 3);
  add("depth", a.set.depth, a.depth, 1);
  add("position", a.set.position, a.position, 3);
  add("uv", a.set.uv, a.uv, 2);
  add("material", a.set.material, a.material, 1);
  add("instance", a.set.instance, a.instance, 1);
  return d;
}

std::vector<std::string> string_list(const py::handle& h) {
  if (py::isinstance<py::str>(h)) {
    std::vector<std::string> out;
    std::string s = h.cast<std::string>(), item;
    for (char c : s + ",") {
      if (c == ',') {
        if (!item.empty()) out.push_back(item);
        item.clear();
      } else {
        item += c;
      }
    }
    return out;
  }
  return h.cast<std::vector<std::string>>();
}

std::string file_label(const std::string& s) { return std::filesystem::path(s).filename().string(); }

py::dict compare(const std::filesystem::path& scene_path, const py::handle& illuminants_in, const py::handle& channels_in,
                 const py::handle& truth_in, const py::handle& reference_in, const py::kwargs& kw) {
  const std::string scene = scene_path.string();
  for (const char* k : {"illuminant", "i", "cube", "uplift", "o", "output"})
    if (kw.contains(k))
      throw Error(std::string("compare: '") + k + "' is not an option of compare (illuminants= and channels= choose what is rendered)");
  // The base job: every option of prism render, with prism compare's defaults.
  cli::RenderRequest req = parse_render(render_argv(scene, kw, {{"res", "320x240"}, {"spp", "64"}}));
  if (!req.frames.empty()) throw Error("compare: --frames is not an option of compare");
  const std::vector<std::string> ils = string_list(illuminants_in.is_none() ? py::str("D65,FL11,HP2") : illuminants_in);
  const std::vector<std::string> names = string_list(channels_in.is_none() ? py::str("truth,moment,sigmoid") : channels_in);
  const std::string truth_scene = truth_in.is_none() ? "" : path_text(truth_in);
  // prism compare's own job (renderer/job/compare_job.h): the channels by
  // name, the reference, the truth pass, without writing a folder.
  render::CompareOptions co;
  co.base = req.job;
  co.illuminants = co.channels = "";
  for (const std::string& n : ils) co.illuminants += (co.illuminants.empty() ? "" : ",") + n;
  for (const std::string& n : names) co.channels += (co.channels.empty() ? "" : ",") + n;
  co.channels_given = !channels_in.is_none();
  co.truth_scene = truth_scene;
  co.reference = reference_in.is_none() ? "" : reference_in.cast<std::string>();
  render::CompareRenders r;
  BackgroundJob bj;
  bj.work = [&] { r = render::render_compare(co); };
  run_in_background(bj);
  const std::vector<render::ChannelSpec>& channels = r.channels;
  const std::vector<render::Film>& films = r.films;
  const std::vector<render::SpectralFilm>& spectra = r.spectra;
  const std::vector<Vec3>& whites = r.whites;
  const size_t ni = r.illuminants.size(), ref = r.reference;
  const std::string& reference = channels[ref].name;
  py::dict images, maps;
  py::list table;
  auto xyz_of = [&](size_t k) { return render::XyzImage{films[k].width, films[k].height, films[k].xyz}; };
  for (size_t i = 0; i < ni; ++i)
    for (size_t c = 0; c < channels.size(); ++c) {
      render::RenderJob cj = r.options.base;
      cj.illuminant = ils[i];
      cj.cube = channels[c].cube;
      cj.scene_path = channels[c].truth && !truth_scene.empty() ? truth_scene : scene;
      Image im = make_image(cj, films[c * ni + i], r.spp);
      im.label = channels[c].name + "-" + file_label(ils[i]);
      if (!spectra.empty()) im.has_spectral = true, im.spectral = spectra[c * ni + i];
      images[py::make_tuple(channels[c].name, ils[i])] = py::cast(std::move(im));
      if (c == ref) continue;
      const std::vector<float> de = render::delta_e_map(xyz_of(ref * ni + i), xyz_of(c * ni + i), whites[i]);
      const render::DeltaEStats s = render::delta_e_stats(de);
      py::dict row;
      row["channel"] = channels[c].name, row["illuminant"] = ils[i];
      row["mean_de00"] = s.mean, row["p95_de00"] = s.p95, row["max_de00"] = s.max;
      table.append(row);
      py::array_t<float> m({py::ssize_t(films[0].height), py::ssize_t(films[0].width)});
      std::copy(de.begin(), de.end(), m.mutable_data());
      maps[py::make_tuple(channels[c].name, ils[i])] = m;
    }
  py::dict d;
  d["reference"] = reference;
  d["channels"] = [&] {
    std::vector<std::string> v;
    for (const auto& c : channels) v.push_back(c.name);
    return v;
  }();
  d["illuminants"] = ils;
  d["table"] = table;
  d["images"] = images;
  d["delta_e00"] = maps;
  d["seconds"] = r.seconds;
  return d;
}

}  // namespace

void register_render(py::module_& m) {
  py::class_<StopToken>(m, "StopToken", R"(A request to stop a render, settable from any thread:

    token = prism.StopToken()
    threading.Timer(5.0, token.set).start()
    image = prism.render("scene.gltf", spp=4096, stop=token)   # image.spp < 4096

The render finishes its current pass (8 samples per pixel) and returns what it has.)")
      .def(py::init<>())
      .def("set", [](StopToken& t) { t.flag.store(true); }, "Ask the render to stop after its current pass.")
      .def("is_set", [](const StopToken& t) { return t.flag.load(); })
      .def("clear", [](StopToken& t) { t.flag.store(false); });

  py::class_<Image>(m, "Image", R"(A rendered image. Arrays are numpy views of prism's own buffers (no copy),
valid as long as the Image lives:

  xyz       float32 (H, W, 3): the film, CIE 1931 XYZ (a white diffuser under a unit
            environment has Y = 1)
  rgb       float32 (H, W, 3): linear RGB of the scene space (--space), white balanced
            with --white-balance: the R, G, B that `prism render` writes to the EXR
  spectral  float32 (H, W, N) binned spectral radiance (--spectral), None without it;
            wavelengths: the N bin centres in nm
  aov       {name: array}: the --aov layers (albedo, normal, position (H, W, 3), uv
            (H, W, 2), depth, material, instance (H, W))
  spp       samples per pixel rendered (fewer than asked when stopped or timed out))")
      .def_property_readonly("xyz", [](const py::object& self) {
        const Image& im = self.cast<const Image&>();
        return view(self, im.film.xyz.data(), {im.film.height, im.film.width, 3});
      })
      .def_property_readonly("rgb", [](const py::object& self) {
        const Image& im = self.cast<const Image&>();
        return view(self, im.rgb.data(), {im.film.height, im.film.width, 3});
      })
      .def_property_readonly("spectral", [](const py::object& self) -> py::object {
        const Image& im = self.cast<const Image&>();
        if (!im.has_spectral) return py::none();
        return view(self, im.spectral.data().data(), {im.film.height, im.film.width, im.spectral.bins().count});
      })
      .def_property_readonly("wavelengths", [](const Image& im) -> py::object {
        if (!im.has_spectral) return py::none();
        py::array_t<double> a(im.spectral.bins().count);
        for (int i = 0; i < im.spectral.bins().count; ++i) a.mutable_data()[i] = im.spectral.bins().centre(i);
        return a;
      }, "centres of the spectral bins in nm (None without --spectral)")
      .def_property_readonly("aov", &aov_dict)
      .def_property_readonly("material_names", [](const Image& im) { return im.aov.material_names; },
                             "names of the ids in aov['material']")
      .def_property_readonly("instance_names", [](const Image& im) { return im.aov.instance_names; },
                             "names of the ids in aov['instance']")
      .def_readonly("spp", &Image::spp, "samples per pixel rendered")
      .def_readonly("spp_requested", &Image::spp_requested)
      .def_readonly("stopped", &Image::stopped, "stopped early (StopToken, progress returning False, Ctrl-C)")
      .def_readonly("interrupted", &Image::interrupted, "stopped by Ctrl-C")
      .def_readonly("summary", &Image::summary, "the line `prism render` prints")
      .def_readonly("label", &Image::label)
      .def_property_readonly("width", [](const Image& im) { return im.film.width; })
      .def_property_readonly("height", [](const Image& im) { return im.film.height; })
      .def_property_readonly("seconds", [](const Image& im) { return im.stats.seconds; }, "rendering time")
      .def_property_readonly("illuminant", [](const Image& im) { return im.job.illuminant; })
      .def_property_readonly("space", [](const Image& im) { return im.job.space; })
      .def("save", &save, py::arg("path"), py::arg("png") = py::none(),
           R"(Writes the OpenEXR (and PNG preview unless png=False or the render had
--no-png) exactly as `prism render -o path` with the same options writes it.)")
      .def("__repr__", [](const Image& im) {
        return "<prism.Image " + std::to_string(im.film.width) + "x" + std::to_string(im.film.height) + " " +
               std::to_string(im.spp) + " spp" + (im.label.empty() ? "" : " " + im.label) + ">";
      });

  m.def("render", &render, py::arg("scene"),
        R"(render(scene, *, progress=None, stop=None, **options) -> Image

Renders a glTF scene exactly as `prism render` does. Every option of
`prism render --help` is a keyword argument, named as on the command line
with '_' for '-': spp=64, res=(640, 360) or '640x360', illuminant='FL11',
uplift='sigmoid', cube='my.cube', max_depth=8, env_map='sky.exr',
env_rotate=90, spectral='380:780:5', aov='albedo,normal' or a list,
look_from=(0, 1, 3), half=True (flags take True), o='out.exr' (also write the
files; optional here) ... The same checks run and a bad option raises
prism.Error with the line `prism render` prints.

progress: callable(fraction in [0, 1]), called about every 50 ms from the
    calling thread; returning False stops the render.
stop: a StopToken another thread may set.
Ctrl-C stops the render after its current pass and returns the image so far
(image.interrupted). The GIL is released while rendering.
With frames='A:B' returns a list of Images, one per frame.)");

  m.def("compare", &compare, py::arg("scene"), py::kw_only(), py::arg("illuminants") = py::none(),
        py::arg("channels") = py::none(), py::arg("truth") = py::none(), py::arg("reference") = py::none(),
        R"(compare(scene, *, illuminants='D65,FL11,HP2', channels='truth,moment,sigmoid',
        truth=None, reference=None, **options) -> dict

`prism compare`'s renders and table: every channel (truth, moment, sigmoid or cube
files / builtin names) under every illuminant in one pass with the same paths.
truth: a scene with measured materials for the truth channel; reference: the
channel the ΔE00 maps compare against (default truth, else the first).
options: the options of prism render (res='320x240' and spp=64 by default, as
prism compare; seed, max_depth, camera, env_map, space, variant, spectral, ...).

Returns {'reference', 'channels', 'illuminants',
  'table': [{'channel', 'illuminant', 'mean_de00', 'p95_de00', 'max_de00'}]
           (the rows of table.csv),
  'images': {(channel, illuminant): Image} (rgb: linear sRGB, not white balanced,
           as DIR/<channel>-<illuminant>.exr),
  'delta_e00': {(channel, illuminant): (H, W) ΔE00 map against the reference},
  'seconds'}.)");
}

}  // namespace prism::python
