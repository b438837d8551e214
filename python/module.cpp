// `import prism`: the Python module (docs/python.md). The entry point: the
// exception type and the registration of each topic's file.
#include "python/module.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace prism::python {

bool is_path(const py::handle& h) { return py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__"); }

std::string path_text(const py::handle& h) {
  return py::str(py::module_::import("os").attr("fspath")(h)).cast<std::string>();
}

std::string argument_text(const py::handle& value, const std::string& join) {
  if (is_path(value)) return path_text(value);
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string out;
    for (const py::handle item : value) {
      if (!out.empty()) out += join;
      out += argument_text(item, join);
    }
    return out;
  }
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  // numbers (also numpy scalars): Python's repr is the shortest string that
  // reads back as the same double
  return py::repr(value).cast<std::string>();
}

std::vector<std::string> kwargs_to_argv(const py::kwargs& kwargs, const std::vector<std::string>& skip) {
  std::vector<std::string> argv;
  for (const auto& [key, value] : kwargs) {
    std::string name = key.cast<std::string>();
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    if (value.is_none()) continue;
    for (char& c : name)
      if (c == '_') c = '-';
    const std::string flag = name.size() == 1 ? "-" + name : "--" + name;
    if (py::isinstance<py::bool_>(value)) {
      if (value.cast<bool>()) argv.push_back(flag);
      continue;
    }
    argv.push_back(flag);
    // The resolution may be given as (W, H).
    argv.push_back(argument_text(value, name == "res" ? "x" : ","));
  }
  return argv;
}

SpectraTable spectra_from_arrays(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                                 const std::string& what) {
  const auto wl = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(wavelengths);
  auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!wl || wl.ndim() != 1) throw Error(what + ": wavelengths must be a 1-D array of nm");
  if (!v || (v.ndim() != 1 && v.ndim() != 2)) throw Error(what + ": values must be an (N,) or (K, N) array");
  const size_t n = size_t(wl.shape(0));
  const size_t k = v.ndim() == 1 ? 1 : size_t(v.shape(0));
  const size_t vn = size_t(v.shape(v.ndim() - 1));
  if (n == 0) throw Error(what + ": no wavelengths");
  if (vn != n)
    throw Error(what + ": values have " + std::to_string(vn) + " samples per spectrum, wavelengths " + std::to_string(n) +
                " (values are (K, N): one spectrum per row)");
  if (k == 0) throw Error(what + ": no spectra");
  SpectraTable t;
  const double* w = wl.data();
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(w[i]) || w[i] <= 0)
      throw Error(what + ": wavelength " + py::repr(py::float_(w[i])).cast<std::string>() + " nm is not positive");
    if (i > 0 && !(w[i] > w[i - 1]))
      throw Error(what + ": wavelengths do not increase at index " + std::to_string(i));
    t.wavelengths.push_back(w[i]);
  }
  if (names.is_none()) {
    for (size_t c = 0; c < k; ++c) t.names.push_back("s" + std::to_string(c));
  } else if (py::isinstance<py::str>(names)) {
    t.names.push_back(names.cast<std::string>());
  } else {
    for (const py::handle s : names) t.names.push_back(py::str(s).cast<std::string>());
  }
  if (t.names.size() != k)
    throw Error(what + ": " + std::to_string(t.names.size()) + " names for " + std::to_string(k) + " spectra");
  for (size_t c = 0; c < k; ++c) {
    if (t.names[c].empty() || t.names[c].find(',') != std::string::npos)
      throw Error(what + ": name '" + t.names[c] + "' is empty or holds a comma");
    for (size_t d = 0; d < c; ++d)
      if (t.names[d] == t.names[c]) throw Error(what + ": name '" + t.names[c] + "' appears twice");
    const double* row = v.data() + c * n;
    std::vector<double> col(row, row + n);
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(col[i]) || col[i] < 0)
        throw Error(what + ": spectrum '" + t.names[c] + "' at " + py::repr(py::float_(w[i])).cast<std::string>() +
                    " nm: value " + py::repr(py::float_(col[i])).cast<std::string>() + " is negative or not finite");
    t.columns.push_back(std::move(col));
  }
  return t;
}

}  // namespace prism::python

PYBIND11_MODULE(prism, m) {
  using namespace prism::python;
  m.doc() =
      "prism: spectral rendering of RGB glTF scenes and spectral uplifting, from Python.\n\n"
      "The same code as the `prism` executable: cubes (Cube.load, Cube.query, fit_moment_cube,\n"
      "fit_sigmoid_cube, evaluate), colorimetry (illuminant, spectrum_to_xyz, xyz_to_lab, ciede2000, ...),\n"
      "rendering (render, compare, read_exr). Every bad argument raises prism.Error with the\n"
      "one-line message the command line prints. Reference: docs/python.md.";
  // prism::Error (every user mistake) -> prism.Error with its one line.
  static py::exception<prism::Error> error(m, "Error", PyExc_ValueError);
  error.doc() = "A bad input: the one-line message `prism` prints (without its 'prism: ' prefix).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const prism::Error& e) {
      error(e.what());
    }
  });
  register_cubes(m);
  register_colorimetry(m);
  register_fitting(m);
  register_render(m);
  register_images(m);
}
