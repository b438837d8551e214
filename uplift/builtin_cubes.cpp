#include "uplift/builtin_cubes.h"

#include <map>

namespace prism {
namespace {

std::map<std::string, std::string_view>& registry() {
  static std::map<std::string, std::string_view> r;
  return r;
}

}  // namespace

void register_builtin_cube(const char* name, const char* data, size_t size) {
  registry()[name] = std::string_view(data, size);
}

const std::string_view* builtin_cube(const std::string& name) {
  auto it = registry().find(name);
  return it == registry().end() ? nullptr : &it->second;
}

}  // namespace prism
