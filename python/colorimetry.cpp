// Colorimetry from Python (uplift/colorimetry.h, uplift/rgb_space.h): the
// illuminants, spectrum -> XYZ / CIELAB / linear RGB of an output space
// (what `prism spectrum` prints, as arrays), XYZ -> Lab, CIEDE2000.
#include "common/error.h"
#include "python/module.h"
#include "uplift/colorimetry.h"
#include "uplift/illuminant.h"
#include "uplift/rgb_space.h"

namespace prism::python {
namespace {

py::array_t<double> grid_array(const GridSpectrum& g) {
  py::array_t<double> a(kGridCount);
  std::copy(g.begin(), g.end(), a.mutable_data());
  return a;
}

py::array_t<double> vec_array(const Vec3& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

py::array_t<double> mat_array(const Mat3& m) {
  py::array_t<double> a({3, 3});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.mutable_data()[i * 3 + j] = m[i][j];
  return a;
}

// (K, 3) results, or (3,) when the input was one spectrum.
py::array_t<double> rows_array(const std::vector<Vec3>& rows, bool one) {
  py::array_t<double> a(one ? std::vector<py::ssize_t>{3} : std::vector<py::ssize_t>{py::ssize_t(rows.size()), 3});
  for (size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) a.mutable_data()[i * 3 + k] = rows[i][k];
  return a;
}

bool one_spectrum(const py::handle& values) {
  return py::array::ensure(values) && py::array::ensure(values).ndim() == 1;
}

// Vec3 rows of an (N, 3) or (3,) array.
std::vector<Vec3> triples(const py::handle& h, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || !((a.ndim() == 2 && a.shape(1) == 3) || (a.ndim() == 1 && a.shape(0) == 3)))
    throw Error(std::string(what) + ": must be an (N, 3) array or one triple");
  const size_t n = a.ndim() == 1 ? 1 : size_t(a.shape(0));
  std::vector<Vec3> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = {a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]};
  return out;
}
bool is_one(const py::handle& h) { return py::array::ensure(h) && py::array::ensure(h).ndim() == 1; }

enum class Quantity { Xyz, Lab, Rgb };

py::array_t<double> of_spectra(const py::handle& wavelengths, const py::handle& values, const std::string& il_name,
                               Quantity q, const std::string& space_name) {
  const SpectraTable t = spectra_from_arrays(wavelengths, values, py::none(), "spectra");
  const Illuminant il = illuminant(il_name);
  const SpectrumToRgb to_rgb(rgb_space(space_name), il);
  const Colorimeter& cm = to_rgb.colorimeter();
  std::vector<Vec3> rows;
  for (size_t c = 0; c < t.names.size(); ++c) {
    const GridSpectrum g = t.spectrum(c).on_grid();
    const Vec3 xyz = cm.xyz(g);
    rows.push_back(q == Quantity::Xyz ? xyz : q == Quantity::Lab ? xyz_to_lab(xyz, cm.white()) : to_rgb.rgb(g));
  }
  return rows_array(rows, one_spectrum(values));
}

}  // namespace

void register_colorimetry(py::module_& m) {
  py::class_<Illuminant>(m, "Illuminant", "An illuminant's relative SPD (zero outside its sampled range).")
      .def_readonly("name", &Illuminant::name, "canonical CIE name, or the CSV path")
      .def_property_readonly("wavelengths", [](const Illuminant& i) { return py::array(py::cast(i.spd.wavelengths())); },
                             "nm, as tabulated")
      .def_property_readonly("values", [](const Illuminant& i) { return py::array(py::cast(i.spd.values())); },
                             "relative SPD at `wavelengths`")
      .def_property_readonly("grid", [](const Illuminant& i) { return grid_array(i.grid); },
                             "the SPD on the 1 nm grid 360..830 (471 values), what colorimetry sums")
      .def_property_readonly("white", [](const Illuminant& i) { return vec_array(Colorimeter(i).white()); },
                             "XYZ of the perfect white under it (Y = 1)")
      .def("__repr__", [](const Illuminant& i) { return "<prism.Illuminant " + i.name + ">"; });

  m.def("illuminant", &illuminant, py::arg("name_or_path"),
        R"(A built-in CIE illuminant by name (case-insensitive: 'D65', 'A', 'FL11', 'HP2',
'LED-B1', ...) or a spectra CSV path (its first column). Raises prism.Error.)");
  m.def("illuminant_names", &builtin_illuminant_names, "Canonical names of every built-in illuminant.");
  m.def("table1_illuminants", &table1_illuminant_names,
        "The 24 illuminants of the paper's Table 1 (A, B, C, D50, D55, D65, D75, FL1-FL12, HP1-HP5).");
  m.def("grid_wavelengths", [] {
    py::array_t<double> a(kGridCount);
    for (int i = 0; i < kGridCount; ++i) a.mutable_data()[i] = grid_lambda(i);
    return a;
  }, "The 1 nm grid 360..830 nm on which all colorimetry sums.");

  const char* spectra_doc = R"(
wavelengths: (N,) nm, strictly increasing; values: (N,) one reflectance or (K, N),
one per row (held constant outside the sampled range, linearly interpolated to the
1 nm grid). Returns (3,) or (K, 3).)";
  m.def("spectrum_to_xyz",
        [](const py::handle& w, const py::handle& v, const std::string& il) { return of_spectra(w, v, il, Quantity::Xyz, "srgb"); },
        py::arg("wavelengths"), py::arg("values"), py::arg("illuminant") = "D65",
        (std::string("CIE 1931 XYZ of reflectances under an illuminant (a perfect white has Y = 1).") + spectra_doc).c_str());
  m.def("spectrum_to_lab",
        [](const py::handle& w, const py::handle& v, const std::string& il) { return of_spectra(w, v, il, Quantity::Lab, "srgb"); },
        py::arg("wavelengths"), py::arg("values"), py::arg("illuminant") = "D65",
        (std::string("CIELAB relative to the illuminant's perfect white.") + spectra_doc).c_str());
  m.def("spectrum_to_rgb",
        [](const py::handle& w, const py::handle& v, const std::string& il, const std::string& space) {
          return of_spectra(w, v, il, Quantity::Rgb, space);
        },
        py::arg("wavelengths"), py::arg("values"), py::arg("illuminant") = "D65", py::arg("space") = "srgb",
        (std::string("Linear RGB of an output space ('srgb' or 'wrgb'): XYZ under the illuminant,\n"
                     "Bradford-adapted to the space's white (a flat spectrum v gives (v, v, v)).") + spectra_doc).c_str());
  m.def("colorimetry",
        [](const py::handle& w, const py::handle& v, const py::handle& names, const py::handle& ils) {
          const SpectraTable t = spectra_from_arrays(w, v, names, "spectra");
          std::vector<std::string> il_names =
              py::isinstance<py::str>(ils) ? split_illuminant_list(ils.cast<std::string>()) : ils.cast<std::vector<std::string>>();
          if (il_names.empty()) throw Error("--illuminant: empty list");
          const size_t k = t.names.size(), n = il_names.size();
          py::array_t<double> xyz({n, k, size_t(3)}), lab({n, k, size_t(3)}), srgb({n, k, size_t(3)}), wrgb({n, k, size_t(3)});
          std::vector<std::string> canonical;
          for (size_t i = 0; i < n; ++i) {
            const Illuminant il = illuminant(il_names[i]);
            canonical.push_back(il.name);
            const SpectrumToRgb s(rgb_space(RgbSpaceId::SRGB), il), wr(rgb_space(RgbSpaceId::WRGB), il);
            const Colorimeter& cm = s.colorimeter();
            for (size_t c = 0; c < k; ++c) {
              const GridSpectrum g = t.spectrum(c).on_grid();
              const Vec3 x = cm.xyz(g), l = xyz_to_lab(x, cm.white()), a = s.rgb(g), b = wr.rgb(g);
              for (int j = 0; j < 3; ++j) {
                const size_t o = (i * k + c) * 3 + size_t(j);
                xyz.mutable_data()[o] = x[j], lab.mutable_data()[o] = l[j];
                srgb.mutable_data()[o] = a[j], wrgb.mutable_data()[o] = b[j];
              }
            }
          }
          py::dict d;
          d["names"] = t.names, d["illuminants"] = canonical;
          d["xyz"] = xyz, d["lab"] = lab, d["srgb"] = srgb, d["wrgb"] = wrgb;
          return d;
        },
        py::arg("wavelengths"), py::arg("values"), py::arg("names") = py::none(), py::arg("illuminants") = "D65",
        R"(What `prism spectrum --csv` computes, as arrays: for every illuminant (a list, or
'A,D65,FL11' / 'table1') and spectrum, XYZ, CIELAB, linear sRGB and wRGB.
Returns a dict: names, illuminants (canonical), and xyz, lab, srgb, wrgb of shape
(illuminants, spectra, 3).)");

  m.def("xyz_to_lab",
        [](const py::handle& xyz, const py::handle& white) {
          const std::vector<Vec3> v = triples(xyz, "xyz");
          const Vec3 w = triples(white, "white")[0];
          std::vector<Vec3> out;
          for (const Vec3& x : v) out.push_back(xyz_to_lab(x, w));
          return rows_array(out, is_one(xyz));
        },
        py::arg("xyz"), py::arg("white"), "CIELAB of XYZ (N, 3) relative to a white's XYZ.");
  m.def("ciede2000",
        [](const py::handle& a, const py::handle& b) -> py::object {
          const std::vector<Vec3> x = triples(a, "lab1"), y = triples(b, "lab2");
          if (x.size() != y.size() && y.size() != 1 && x.size() != 1)
            throw Error("ciede2000: " + std::to_string(x.size()) + " and " + std::to_string(y.size()) + " colours");
          const size_t n = std::max(x.size(), y.size());
          py::array_t<double> out(static_cast<py::ssize_t>(n));
          for (size_t i = 0; i < n; ++i) out.mutable_data()[i] = ciede2000(x[x.size() == 1 ? 0 : i], y[y.size() == 1 ? 0 : i]);
          if (is_one(a) && is_one(b)) return py::float_(out.data()[0]);
          return out;
        },
        py::arg("lab1"), py::arg("lab2"),
        "CIEDE2000 (Sharma, Wu & Dalal 2005) between CIELAB colours (N, 3) and (N, 3) or one triple.");
  m.def("rgb_space",
        [](const std::string& name) {
          const RgbSpace& s = rgb_space(name);
          py::dict d;
          d["name"] = s.name, d["white"] = s.white_name;
          d["rgb_to_xyz"] = mat_array(s.rgb_to_xyz), d["xyz_to_rgb"] = mat_array(s.xyz_to_rgb);
          d["white_xyz"] = vec_array(s.white_xyz());
          return d;
        },
        py::arg("name"), "An RGB space ('srgb' or 'wrgb'): its white and its matrices (XYZ of the space's white).");
  m.def("bradford",
        [](const py::handle& from, const py::handle& to) { return mat_array(bradford(triples(from, "from")[0], triples(to, "to")[0])); },
        py::arg("from_white"), py::arg("to_white"), "The Bradford adaptation matrix between two whites (XYZ).");
}

}  // namespace prism::python
