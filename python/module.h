#pragma once
// The pieces of the Python module `prism` (python/README.md): one file per
// topic registers its functions and classes on the module. Everything calls
// the code the `prism` executable runs (uplift/, renderer/job/, tools/
// prism_cli); this folder only converts between numpy arrays and that code.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include "uplift/spectra_csv.h"

namespace prism::python {

namespace py = pybind11;

void register_cubes(py::module_& m);        // cubes.cpp: Cube, query
void register_colorimetry(py::module_& m);  // colorimetry.cpp: illuminants, XYZ, Lab, RGB, CIEDE2000
void register_fitting(py::module_& m);      // fitting.cpp: fit_*_cube, evaluate
void register_render(py::module_& m);       // render.cpp: render, Image, compare, stop tokens
void register_images(py::module_& m);       // images.cpp: read_exr

// Spectra given as arrays: wavelengths (N,) strictly increasing nm, values
// (N,) for one spectrum or (K, N) for K spectra, names (K) or none
// ("s0", "s1", ...). Checked as a spectra CSV is (negative or non-finite
// values, non-increasing wavelengths, duplicate names), with messages
// "<what>: <reason>"; throws prism::Error.
SpectraTable spectra_from_arrays(const py::handle& wavelengths, const py::handle& values, const py::handle& names,
                                 const std::string& what);

// A str or os.PathLike as a path string (is_path: whether it is one).
bool is_path(const py::handle& h);
std::string path_text(const py::handle& h);

// A Python value as the text of a command-line argument: str, int, float
// (shortest round-trip repr), os.PathLike, a list or tuple joined with `join`.
std::string argument_text(const py::handle& value, const std::string& join = ",");

// Keyword arguments as command-line options: name_with_underscores=value
// becomes --name-with-underscores VALUE, True a bare flag, False and None
// nothing; one-letter names become -x. `skip`: names handled elsewhere.
std::vector<std::string> kwargs_to_argv(const py::kwargs& kwargs, const std::vector<std::string>& skip = {});

}  // namespace prism::python
