#include "uplift/spectra_csv.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "common/error.h"

namespace prism {
namespace {

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    size_t comma = line.find(',', start);
    cells.push_back(trim(std::string_view(line).substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

[[noreturn]] void fail(const std::string& source, size_t line, const std::string& why) {
  throw Error(source + ":" + std::to_string(line) + ": " + why);
}

double parse_number(const std::string& cell, const std::string& source, size_t line,
                    size_t column, const std::string& column_name) {
  double v = 0;
  const char* b = cell.data();
  const char* e = cell.data() + cell.size();
  if (!cell.empty() && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (cell.empty() || ec == std::errc::invalid_argument || ptr != e)
    fail(source, line, "column " + std::to_string(column + 1) + " (" + column_name +
                           "): '" + cell + "' is not a number");
  if (ec == std::errc::result_out_of_range || !std::isfinite(v))
    fail(source, line, "column " + std::to_string(column + 1) + " (" + column_name +
                           "): '" + cell + "' is not finite");
  return v;
}

}  // namespace

SampledSpectrum SpectraTable::spectrum(size_t column) const {
  return SampledSpectrum(wavelengths, columns.at(column), Extrapolation::Hold);
}

size_t SpectraTable::column_index(const std::string& name, const std::string& source) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw Error(source + ": no column named '" + name + "'");
}

SpectraUnits SpectraUnits::parse(const std::string& list, const std::string& option) {
  SpectraUnits u;
  size_t start = 0;
  for (;;) {
    const size_t comma = list.find(',', start);
    const std::string item = trim(std::string_view(list).substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item == "nm") u.wavelength = Wavelength::Nanometre;
    else if (item == "um" || item == "\u00b5m" || item == "micrometre" || item == "micron") u.wavelength = Wavelength::Micrometre;
    else if (item == "fraction") u.value = Value::Fraction;
    else if (item == "percent" || item == "%") u.value = Value::Percent;
    else if (!item.empty()) throw Error(option + ": '" + item + "' is not one of nm, um, fraction, percent");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return u;
}

namespace {

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Units and plausibility (issue 29): a file in µm or percent renders as
// flat grey or L* = 343 when read as nm and fractions, so it is refused
// with the fix named unless its units are given; noise just below zero is
// clamped with a warning.
void check_units(SpectraTable& t, const std::string& source, SpectrumKind kind, const SpectraUnits& units) {
  using U = SpectraUnits;
  if (units.wavelength == U::Wavelength::Micrometre) {
    for (double& l : t.wavelengths) l *= 1000.0;
  } else if (t.wavelengths.back() < 100.0) {
    throw Error(source + ": wavelengths " + g(t.wavelengths.front()) + ".." + g(t.wavelengths.back()) +
                " look like micrometres, prism reads nanometres: multiply them by 1000 or give --units um");
  }
  for (size_t c = 0; c < t.columns.size(); ++c) {
    std::vector<double>& col = t.columns[c];
    const std::string what = "column " + std::to_string(c + 2) + " (" + t.names[c] + ")";
    if (kind == SpectrumKind::Reflectance) {
      if (units.value == U::Value::Percent) {
        for (double& v : col) v /= 100.0;
      } else if (units.value == U::Value::Auto) {
        double hi = 0;
        for (double v : col) hi = std::max(hi, v);
        if (hi > 2.0)
          throw Error(source + ": " + what + ": reflectance up to " + g(hi) +
                      " looks like percent, prism reads fractions (0-1): divide by 100 or give --units percent "
                      "(--units fraction keeps it)");
      }
    }
    double peak = 0;
    for (double v : col) peak = std::max(peak, v);
    const double tolerance = kind == SpectrumKind::Reflectance ? kNegativeTolerance : kNegativeTolerance * peak;
    size_t clamped = 0;
    double lowest = 0;
    for (size_t r = 0; r < col.size(); ++r) {
      if (col[r] >= 0) continue;
      if (col[r] < -tolerance)
        throw Error(source + ": " + what + " at " + g(t.wavelengths[r]) + " nm: negative " +
                    (kind == SpectrumKind::Reflectance ? "reflectance " : "power ") + g(col[r]) + " (below the " +
                    (kind == SpectrumKind::Reflectance ? "noise tolerance -" + g(tolerance)
                                                       : "noise tolerance of 1% of the peak, -" + g(tolerance)) +
                    ")");
      lowest = std::min(lowest, col[r]);
      col[r] = 0;
      ++clamped;
    }
    if (clamped)
      t.warnings.push_back(source + ": " + what + ": " + std::to_string(clamped) + " value" + (clamped > 1 ? "s" : "") +
                           " between " + g(lowest) + " and 0 clamped to 0 (measurement noise)");
  }
}

}  // namespace

SpectraTable parse_spectra_csv(const std::string& text, const std::string& source,
                               SpectrumKind kind, const SpectraUnits& units) {
  SpectraTable t;
  std::istringstream in(text);
  std::string raw;
  size_t line_no = 0;
  bool have_header = false;
  if (text.find('\0') != std::string::npos)
    throw Error(source + ": binary data, not a CSV file");
  while (std::getline(in, raw)) {
    ++line_no;
    std::string line = trim(raw);
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line = line.substr(3);  // BOM
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells = split_cells(line);
    if (!have_header) {
      if (cells[0] != "wavelength_nm")
        fail(source, line_no, "header must start with 'wavelength_nm', found '" + cells[0] + "'");
      if (cells.size() < 2) fail(source, line_no, "header names no spectrum column");
      for (size_t c = 1; c < cells.size(); ++c) {
        if (cells[c].empty()) fail(source, line_no, "column " + std::to_string(c + 1) + " has an empty name");
        for (size_t d = 1; d < c; ++d)
          if (cells[d] == cells[c]) fail(source, line_no, "column name '" + cells[c] + "' appears twice");
        t.names.push_back(cells[c]);
      }
      t.columns.resize(t.names.size());
      have_header = true;
      continue;
    }
    if (cells.size() != t.names.size() + 1)
      fail(source, line_no, "row has " + std::to_string(cells.size()) + " cells, header has " +
                                std::to_string(t.names.size() + 1));
    const double lambda = parse_number(cells[0], source, line_no, 0, "wavelength_nm");
    if (lambda <= 0) fail(source, line_no, "wavelength " + cells[0] + " nm is not positive");
    if (!t.wavelengths.empty() && !(lambda > t.wavelengths.back()))
    {
      char prev[32];
      std::snprintf(prev, sizeof prev, "%g", t.wavelengths.back());
      fail(source, line_no, "wavelength " + cells[0] + " nm does not increase (previous row: " + prev + " nm)");
    }
    t.wavelengths.push_back(lambda);
    for (size_t c = 1; c < cells.size(); ++c) {
      const double v = parse_number(cells[c], source, line_no, c, t.names[c - 1]);
      // Far below zero is an error here, with its line; small negatives
      // are noise (check_units) once the column's units are known.
      if (v < -kNegativeTolerance * (units.value == SpectraUnits::Value::Percent ? 100.0 : 1.0) &&
          kind == SpectrumKind::Reflectance)
        fail(source, line_no, std::string("column ") + std::to_string(c + 1) + " (" + t.names[c - 1] +
                                  "): negative reflectance " + cells[c] + " (values down to -" +
                                  g(kNegativeTolerance) + " are clamped as measurement noise)");
      t.columns[c - 1].push_back(v);
    }
  }
  if (!have_header) throw Error(source + ": empty file (no header 'wavelength_nm,...')");
  if (t.wavelengths.empty()) throw Error(source + ": no data rows after the header");
  check_units(t, source, kind, units);
  return t;
}

std::string read_text_file(const std::string& path, size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size < 0) throw Error(path + ": cannot determine the file size");
  if (static_cast<uint64_t>(size) > max_bytes)
    throw Error(path + ": file is " + std::to_string(size) + " bytes, more than the limit of " +
                std::to_string(max_bytes));
  f.seekg(0);
  std::string s(static_cast<size_t>(size), '\0');
  if (size > 0 && !f.read(s.data(), size)) throw Error(path + ": read error");
  return s;
}

SpectraTable read_spectra_csv(const std::string& path, SpectrumKind kind, const SpectraUnits& units) {
  SpectraTable t = parse_spectra_csv(read_text_file(path, 64u << 20), path, kind, units);
  for (const std::string& w : t.warnings) std::fprintf(stderr, "prism: warning: %s\n", w.c_str());
  return t;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw Error(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot rename the finished file into place (" + ec.message() + ")");
  }
}

void write_spectra_csv(const std::string& path, const SpectraTable& t, const std::string& comment) {
  std::ostringstream o;
  o.precision(9);
  if (!comment.empty()) o << "# " << comment << "\n";
  o << "wavelength_nm";
  for (const std::string& n : t.names) o << ',' << n;
  o << '\n';
  for (size_t r = 0; r < t.wavelengths.size(); ++r) {
    o << t.wavelengths[r];
    for (const auto& c : t.columns) o << ',' << c[r];
    o << '\n';
  }
  write_file_atomically(path, o.str());
}

}  // namespace prism
