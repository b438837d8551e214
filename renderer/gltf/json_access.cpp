#include "renderer/gltf/json_access.h"

#include <cmath>
#include <cstdio>

namespace prism::render::gltf {

const Json* object_member(const Document& d, const Json& o, const char* key, const std::string& what) {
  const Json* v = member(o, key);
  if (v && !v->is_object()) d.fail(what + ": " + key + " must be an object");
  return v;
}

const Json* array_member(const Document& d, const Json& o, const char* key, const std::string& what) {
  const Json* v = member(o, key);
  if (v && !v->is_array()) d.fail(what + ": " + key + " must be an array");
  return v;
}

int64_t integer(const Document& d, const Json& o, const char* key, int64_t fallback, const std::string& what) {
  const Json* v = member(o, key);
  if (!v) return fallback;
  if (v->is_number_unsigned()) {
    const uint64_t u = v->get<uint64_t>();
    if (u > uint64_t(INT64_MAX)) d.fail(what + ": " + key + " " + std::to_string(u) + " is too large");
    return int64_t(u);
  }
  // Integral floats (`1.0`) arrive as integers (json_parse.cpp).
  if (v->is_number_float()) {
    char shown[32];
    std::snprintf(shown, sizeof shown, "%.10g", v->get<double>());
    d.fail(what + ": " + key + " " + shown + " is not an integer (an index or count must be a whole number)");
  }
  if (v->is_number_integer()) d.fail(what + ": " + key + " " + std::to_string(v->get<int64_t>()) + " is negative");
  d.fail(what + ": " + key + " must be a non-negative integer");
}

int index_into(const Document& d, const Json& o, const char* key, const char* array, const std::string& what) {
  const int64_t i = integer(d, o, key, -1, what);
  if (i < 0) return -1;
  const size_t n = d.array(array).size();
  if (uint64_t(i) >= n)
    d.fail(what + ": " + key + " " + std::to_string(i) + " does not exist (the file has " + std::to_string(n) + " " +
           array + ")");
  return int(i);
}

double number(const Document& d, const Json& o, const char* key, double fallback, const std::string& what, double lo,
              double hi) {
  const Json* v = member(o, key);
  if (!v) return fallback;
  if (!v->is_number()) d.fail(what + ": " + key + " must be a number");
  const double x = v->get<double>();
  if (!std::isfinite(x)) d.fail(what + ": " + key + " is not finite");
  if (x < lo || x > hi)
    d.fail(what + ": " + key + " " + std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
  return x;
}

bool boolean(const Document& d, const Json& o, const char* key, bool fallback, const std::string& what) {
  const Json* v = member(o, key);
  if (!v) return fallback;
  if (!v->is_boolean()) d.fail(what + ": " + key + " must be true or false");
  return v->get<bool>();
}

std::string string(const Document& d, const Json& o, const char* key, const std::string& fallback,
                   const std::string& what) {
  const Json* v = member(o, key);
  if (!v) return fallback;
  if (!v->is_string()) d.fail(what + ": " + key + " must be a string");
  return v->get<std::string>();
}

std::vector<double> numbers(const Document& d, const Json& o, const char* key, size_t n,
                            const std::vector<double>& fallback, const std::string& what) {
  const Json* v = member(o, key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != n)
    d.fail(what + ": " + key + " must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const Json& e : *v) {
    if (!e.is_number()) d.fail(what + ": " + key + " must be an array of " + std::to_string(n) + " numbers");
    const double x = e.get<double>();
    if (!std::isfinite(x)) d.fail(what + ": " + key + " is not finite");
    out.push_back(x);
  }
  return out;
}

}  // namespace prism::render::gltf
