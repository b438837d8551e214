#include "uplift/builtin_data.h"

namespace prism::builtin {

const std::string* find_file(std::string_view name) {
  for (const EmbeddedFile& f : embedded_files())
    if (name == f.name) return &f.text;
  return nullptr;
}

}  // namespace prism::builtin
