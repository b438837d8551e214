// prism.Cube: load (file or built-in name), header fields, save, and
// query: (N, 3) RGB -> (N, M) reflectances through the lookup `prism query`
// makes (uplift_at, uplift/evaluation.h), rows in parallel, the GIL released.
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "common/error.h"
#include "python/cube.h"
#include "python/module.h"
#include "tools/wavelength_range.h"
#include "uplift/builtin_cubes.h"
#include "uplift/evaluation.h"
#include "uplift/moment_cube.h"
#include "uplift/moments.h"

namespace prism::python {

const Uplifter& Cube::uplifter(Interpolation interp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = interp == Interpolation::Coefficients && header.model == CubeModel::Sigmoid ? coeff_ : spectra_;
  if (!slot) slot = uplifter_from_bytes(bytes, source, interp);
  return *slot;
}

std::shared_ptr<Cube> Cube::from_bytes(std::string bytes, std::string source) {
  auto c = std::make_shared<Cube>();
  c->header = decode_cube(bytes, source).header;
  c->bytes = std::move(bytes);
  c->source = std::move(source);
  return c;
}

std::shared_ptr<Cube> Cube::load(const std::string& name) {
  // The same lookup as load_uplifter: a built-in name, else a file.
  std::string bytes;
  if (const std::string_view* b = builtin_cube(name)) {
    bytes.assign(b->data(), b->size());
  } else if (name.rfind("builtin-", 0) == 0) {
    throw Error("unknown built-in cube '" + name +
                "' (built in: builtin-sigmoid-srgb, builtin-sigmoid-wrgb, builtin-moment-srgb)");
  } else {
    bytes = read_text_file(name, size_t(4) << 30);
  }
  auto c = from_bytes(std::move(bytes), name);
  c->uplifter(Interpolation::Spectra);  // a malformed payload fails here, not at the first query
  return c;
}

namespace {

Interpolation parse_interp(const std::string& s) {
  if (s == "coeff") return Interpolation::Coefficients;
  if (s == "spectral") return Interpolation::Spectra;
  throw Error("--interp: '" + s + "' is not one of coeff, spectral");
}

// wavelengths: "START:END:STEP" (as prism query) or an array of nm.
std::vector<float> query_wavelengths(const py::handle& w) {
  if (py::isinstance<py::str>(w)) return cli::parse_wavelength_range(w.cast<std::string>());
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(w);
  if (!a || a.ndim() != 1 || a.shape(0) == 0) throw Error("--wavelengths: must be 'start:end:step' or a 1-D array of nm");
  std::vector<float> out(a.data(), a.data() + a.shape(0));
  for (float l : out)
    if (!(l >= kLambdaMin && l <= kLambdaMax)) throw Error("--wavelengths: range must lie inside 360..830 nm");
  return out;
}

py::array_t<float> query(const Cube& cube, const py::handle& rgb_in, const py::handle& wavelengths,
                         const std::string& interp, int threads, const py::object& out_in) {
  const auto rgb = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(rgb_in);
  if (!rgb || (!(rgb.ndim() == 2 && rgb.shape(1) == 3) && !(rgb.ndim() == 1 && rgb.shape(0) == 3)))
    throw Error("rgb: must be an (N, 3) array of linear RGB (or one RGB triple)");
  const std::vector<float> lambdas = query_wavelengths(wavelengths);
  const Uplifter& up = cube.uplifter(parse_interp(interp));
  const size_t n = rgb.ndim() == 1 ? 1 : size_t(rgb.shape(0)), m = lambdas.size();
  const std::vector<py::ssize_t> shape = rgb.ndim() == 1 ? std::vector<py::ssize_t>{py::ssize_t(m)}
                                                          : std::vector<py::ssize_t>{py::ssize_t(n), py::ssize_t(m)};
  // out=: the caller's array (no allocation: a fresh result of 10^6 x 95
  // floats costs more in page faults than in lookups).
  py::array_t<float> out;
  if (out_in.is_none()) {
    out = py::array_t<float>(shape);
  } else {
    const py::array a = py::array::ensure(out_in);
    if (!a || a.dtype().kind() != 'f' || a.itemsize() != 4) throw Error("out: must be a float32 numpy array");
    out = py::reinterpret_borrow<py::array_t<float>>(a);
    if (!(out.flags() & py::array::c_style) || !out.writeable() || out.ndim() != py::ssize_t(shape.size()) ||
        !std::equal(shape.begin(), shape.end(), out.shape()))
      throw Error("out: must be a writeable C-contiguous float32 array of shape (" + std::to_string(n) + ", " +
                  std::to_string(m) + ")");
  }
  const float* in = rgb.data();
  float* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
    // Rows are independent: any split gives the same numbers.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) uplift_at(up, in + 3 * i, lambdas.data(), m, o + m * i);
    });
  }
  return out;
}

py::array_t<float> lambdas_array(const py::handle& w) {
  const std::vector<float> l = query_wavelengths(w);
  py::array_t<float> a(static_cast<py::ssize_t>(l.size()));
  std::copy(l.begin(), l.end(), a.mutable_data());
  return a;
}

const char* status_name(ConstraintStatus s) {
  switch (s) {
    case ConstraintStatus::Seeded: return "seeded";
    case ConstraintStatus::Collision: return "collision";
    case ConstraintStatus::OutsideCube: return "outside";
    case ConstraintStatus::Metamer: return "metamer";
  }
  return "?";
}

const MomentCube& moment_of(const Cube& c) {
  if (c.header.model != CubeModel::Moment) throw Error(c.source + ": not a moment cube");
  return static_cast<const MomentCube&>(c.uplifter(Interpolation::Spectra));
}

}  // namespace

void register_cubes(py::module_& m) {
  py::class_<Cube, std::shared_ptr<Cube>>(m, "Cube", R"(An uplifting cube: a sigmoid (JH19) or constrained moment cube.

Load one with Cube.load(path_or_builtin_name) or fit one with fit_moment_cube /
fit_sigmoid_cube. query() uplifts linear RGB of the cube's space to reflectance
spectra; save() writes the cube file (the bytes `prism fit` writes).)")
      .def_static("load", [](const py::handle& h) { return Cube::load(path_text(h)); }, py::arg("name_or_path"),
                  R"(Loads a cube file written by `prism fit`, or a built-in cube:
'builtin-sigmoid-srgb', 'builtin-sigmoid-wrgb', 'builtin-moment-srgb'.
Raises prism.Error for a missing, truncated or corrupted file.)")
      .def_static("from_bytes", [](py::bytes b, const std::string& source) { return Cube::from_bytes(std::string(b), source); },
                  py::arg("data"), py::arg("source") = "bytes", "A cube from the bytes of a cube file.")
      .def("query", &query, py::arg("rgb"), py::arg("wavelengths") = "360:830:5", py::arg("interp") = "spectral",
           py::arg("threads") = 0, py::arg("out") = py::none(),
           R"(Uplifts linear RGB of the cube's space to reflectances.

rgb: (N, 3) array (or one triple); components are clamped to [0, 1].
wavelengths: 'START:END:STEP' in nm, END included (as `prism query --wavelengths`),
    or a 1-D array of nm inside 360..830.
interp: 'spectral' or 'coeff' (sigmoid cubes: interpolate spectra or coefficients
    inside a voxel; moment cubes always interpolate spectra).
threads: worker threads (0: all cores); the result does not depend on it.
out: a float32 C-contiguous (N, M) array to write into (and return), for
    repeated queries of many RGBs: a new result array is mostly page faults.
Returns float32 (N, M), bit for bit the numbers of `prism query`'s CSV.)")
      .def_static("wavelengths", &lambdas_array, py::arg("wavelengths") = "360:830:5",
                  "The wavelengths (float32 nm) that query() uses for this argument.")
      .def("save", [](const Cube& c, const std::filesystem::path& path) { write_file_atomically(path.string(), c.bytes); }, py::arg("path"),
           "Writes the cube file (atomically: a temporary file, then a rename).")
      .def("to_bytes", [](const Cube& c) { return py::bytes(c.bytes); }, "The cube file's bytes.")
      .def_property_readonly("model", [](const Cube& c) { return std::string(model_name(c.header.model)); },
                             "'sigmoid' or 'moment'")
      .def_property_readonly("space", [](const Cube& c) { return std::string(rgb_space(c.header.space).name); },
                             "RGB space: 'srgb' or 'wrgb'")
      .def_property_readonly("res", [](const Cube& c) { return c.header.res; }, "lattice points per axis")
      .def_property_readonly("illuminant", [](const Cube& c) { return c.header.illuminant; }, "the fitting illuminant")
      .def_property_readonly("max_delta_e", [](const Cube& c) { return c.header.max_delta_e; },
                             "moment cubes: max FL11 ΔE00 of the stored constraints (0 for sigmoid)")
      .def_property_readonly("settings", [](const Cube& c) { return c.header.settings; }, "the fit settings 'key=value;...'")
      .def_property_readonly("source", [](const Cube& c) { return c.source; })
      .def_property_readonly("report", [](const Cube& c) { return c.report; }, "a fitted cube: what `prism fit` prints")
      .def_property_readonly("description", [](const Cube& c) { return c.uplifter(Interpolation::Spectra).describe(); })
      .def_property_readonly("nbytes", [](const Cube& c) { return c.bytes.size(); }, "size of the cube file")
      .def_property_readonly(
          "constraints",
          [](const Cube& c) {
            py::list out;
            if (c.header.model != CubeModel::Moment) return out;
            const MomentCube& mc = moment_of(c);
            for (size_t i = 0; i < mc.constraint_names().size(); ++i)
              out.append(py::make_tuple(mc.constraint_names()[i], status_name(mc.constraint_status()[i])));
            return out;
          },
          "moment cubes: [(name, status)] for every constraint, status 'seeded', 'collision', 'outside' or 'metamer'")
      .def(
          "stored_spectrum",
          [](const Cube& c, const std::string& name) -> py::object {
            const MomentCube& mc = moment_of(c);
            for (size_t i = 0; i < mc.constraint_names().size(); ++i)
              if (mc.constraint_names()[i] == name) {
                const SeedRep* sd = mc.seed(i);
                if (!sd) return py::none();
                const float* a = mc.seed_lagrange(*sd);
                const GridSpectrum g = reconstruct_on_grid(std::vector<double>(a, a + sd->count));
                py::array_t<double> out(kGridCount);
                std::copy(g.begin(), g.end(), out.mutable_data());
                return out;
              }
            throw Error(c.source + ": no constraint named '" + name + "'");
          },
          py::arg("name"),
          R"(Moment cubes: a seeded constraint's stored moment spectrum on the 1 nm grid
(360..830 nm, 471 values; the round trip of `prism eval --plot`), None if not seeded.)")
      .def("__repr__", [](const Cube& c) {
        return "<prism.Cube " + c.source + ": " + c.uplifter(Interpolation::Spectra).describe() + ">";
      });
}

}  // namespace prism::python
