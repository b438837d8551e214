#include "tools/rgb_csv.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/error.h"

namespace prism::cli {

std::string trim_csv_blanks(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::array<float, 3> parse_rgb_row(const std::string& line, const std::string& where,
                                   std::array<std::string, 3>* cells) {
  std::array<float, 3> v{};
  std::istringstream in(line);
  std::string cell;
  int n = 0;
  while (std::getline(in, cell, ',')) {
    cell = trim_csv_blanks(cell);
    if (n >= 3) throw Error(where + ": more than 3 cells");
    char* end = nullptr;
    const double d = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0') throw Error(where + ": '" + cell + "' is not a number");
    if (!std::isfinite(d)) throw Error(where + ": '" + cell + "' is not finite");
    if (cells) (*cells)[size_t(n)] = cell;
    v[size_t(n++)] = static_cast<float>(d);
  }
  if (n != 3) throw Error(where + ": expected 3 cells, found " + std::to_string(n));
  return v;
}

}  // namespace prism::cli
