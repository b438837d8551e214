#pragma once
// The CSV files of uplift/data, compiled into the binary by
// cmake/embed_text.cmake. Names are relative to uplift/data, e.g.
// "illuminants/FL11.csv" or "reflectances/colorchecker_n_ohta.csv".
#include <string>
#include <string_view>
#include <vector>

namespace prism::builtin {

struct EmbeddedFile {
  const char* name;
  std::string text;
};

const std::vector<EmbeddedFile>& embedded_files();

// The text of an embedded file, or nullptr when there is none of that name.
const std::string* find_file(std::string_view name);

}  // namespace prism::builtin
