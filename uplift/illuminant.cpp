#include "uplift/illuminant.h"

#include <algorithm>
#include <cctype>

#include "uplift/builtin_data.h"
#include "common/error.h"
#include "uplift/spectra_csv.h"

namespace prism {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Illuminant from_table(const SpectraTable& t, const std::string& name) {
  Illuminant il;
  il.name = name;
  il.spd = SampledSpectrum(t.wavelengths, t.columns[0], Extrapolation::Zero);
  il.grid = il.spd.on_grid();
  double sum = 0;
  for (double v : il.grid) sum += v;
  if (!(sum > 0)) throw Error(name + ": the illuminant has no power inside 360-830 nm");
  return il;
}

}  // namespace

std::vector<std::string> builtin_illuminant_names() {
  std::vector<std::string> names;
  const std::string prefix = "illuminants/";
  for (const auto& f : builtin::embedded_files()) {
    std::string n = f.name;
    if (n.rfind(prefix, 0) == 0 && n.size() > prefix.size() + 4)
      names.push_back(n.substr(prefix.size(), n.size() - prefix.size() - 4));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> table1_illuminant_names() {
  std::vector<std::string> n = {"A", "B", "C", "D50", "D55", "D65", "D75"};
  for (int i = 1; i <= 12; ++i) n.push_back("FL" + std::to_string(i));
  for (int i = 1; i <= 5; ++i) n.push_back("HP" + std::to_string(i));
  return n;
}

std::vector<std::string> split_illuminant_list(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    size_t comma = list.find(',', start);
    std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (lower(item) == "table1") {
      for (auto& n : table1_illuminant_names()) out.push_back(n);
    } else if (!item.empty()) {
      out.push_back(item);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

Illuminant illuminant(const std::string& name_or_path) {
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               (name_or_path.size() > 4 &&
                                lower(name_or_path.substr(name_or_path.size() - 4)) == ".csv") ||
                               lower(name_or_path).find(".csv:") != std::string::npos;
  if (!looks_like_path) {
    const std::string want = lower(name_or_path);
    for (const std::string& n : builtin_illuminant_names()) {
      if (lower(n) == want) {
        const std::string file = "illuminants/" + n + ".csv";
        return from_table(parse_spectra_csv(*builtin::find_file(file), "builtin:" + file,
                                            SpectrumKind::Emission),
                          n);
      }
    }
    throw Error("unknown illuminant '" + name_or_path +
                "' (built in: A, B, C, D50..D75, E, FL1..FL12, FL3.1..FL3.15, HP1..HP5, "
                "LED-B1..LED-V2, ID50, ID65, cornell_box_light; or give a CSV path)");
  }
  // FILE.csv:COLUMN names one column of a table (issue 29): a lamp is one
  // spectrum, so a file of several needs the one to use named.
  std::string path = name_or_path, column;
  const size_t colon = lower(name_or_path).rfind(".csv:");
  if (colon != std::string::npos) path = name_or_path.substr(0, colon + 4), column = name_or_path.substr(colon + 5);
  SpectraTable t = read_spectra_csv(path, SpectrumKind::Emission);
  if (!column.empty()) {
    const size_t c = t.column_index(column, path);
    t.columns = {t.columns[c]};
    t.names = {t.names[c]};
  } else if (t.names.size() > 1) {
    throw Error(path + ": " + std::to_string(t.names.size()) + " spectra ('" + t.names[0] + "', '" + t.names[1] +
                "', ...); an illuminant is one: name the column as " + path + ":" + t.names[0]);
  }
  return from_table(t, name_or_path);
}

}  // namespace prism
