#include "renderer/gltf/json_parse.h"

#include <cmath>
#include <vector>

#include "common/error.h"
#include "renderer/gltf/uris.h"

namespace prism::render::gltf {
namespace {

constexpr int kMaxJsonDepth = 256;  // glTF needs ~10

// The parser recurses per nesting level: refuse absurd nesting first.
void check_nesting(const std::string& text, size_t from, size_t to, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = from; i < to; ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth)
        throw Error(file + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

// nlohmann's DOM builder (the one Json::parse uses, so the tree is the
// same), plus the path of the value being read. sax_parse is a template on
// the handler type, so these members hide the base's without virtuals.
class LocatingDomParser : public nlohmann::detail::json_sax_dom_parser<Json> {
  using Base = nlohmann::detail::json_sax_dom_parser<Json>;

 public:
  LocatingDomParser(Json& root, const std::string& file) : Base(root, true), file_(file) {}

  bool null() { return value(Base::null()); }
  bool boolean(bool v) { return value(Base::boolean(v)); }
  bool number_integer(number_integer_t v) { return value(Base::number_integer(v)); }
  bool number_unsigned(number_unsigned_t v) { return value(Base::number_unsigned(v)); }
  // JSON Schema (the draft glTF's schema uses) counts a number with a zero
  // fractional part as an integer: `1.0` is a valid index. Such numbers are
  // stored as integers, so every integer getter accepts them and every
  // number getter still reads them (docs/gltf-loader.md, "Conformance").
  bool number_float(number_float_t v, const string_t& s) {
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9.2e18) {
      if (v >= 0) return value(Base::number_unsigned(number_unsigned_t(v)));
      return value(Base::number_integer(number_integer_t(v)));
    }
    return value(Base::number_float(v, s));
  }
  bool string(string_t& v) { return value(Base::string(v)); }
  bool binary(binary_t& v) { return value(Base::binary(v)); }
  bool start_object(std::size_t n) {
    const bool ok = Base::start_object(n);
    path_.push_back({false, 0, {}});
    return ok;
  }
  bool key(string_t& k) {
    path_.back().key = k;
    return Base::key(k);
  }
  bool end_object() {
    path_.pop_back();
    return value(Base::end_object());
  }
  bool start_array(std::size_t n) {
    const bool ok = Base::start_array(n);
    path_.push_back({true, 0, {}});
    return ok;
  }
  bool end_array() {
    path_.pop_back();
    return value(Base::end_array());
  }

  template <class Exception>
  [[noreturn]] bool parse_error(std::size_t, const std::string& token, const Exception& ex) {
    if constexpr (std::is_same_v<Exception, nlohmann::detail::out_of_range>) {
      // 406, the only out_of_range the parser raises: a number past ±DBL_MAX.
      throw Error(file_ + ": " + place() + ": the number " + printable(token, 40) +
                  " is out of range (beyond ±1.8e308, a double's largest)");
    } else {
      // "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
      std::string msg = ex.what();
      const size_t at = msg.find("parse error");
      if (at != std::string::npos) msg = msg.substr(at);
      throw Error(file_ + ": invalid JSON: " + printable(msg, 200));
    }
  }

 private:
  struct Level {
    bool array;
    size_t index;  // array: the element being read
    std::string key;  // object: the member being read
  };

  // After a complete value: the next array element is one further on.
  bool value(bool ok) {
    if (!path_.empty() && path_.back().array) ++path_.back().index;
    return ok;
  }

  // The JSON pointer of the value being read ("/nodes/0/translation/0").
  std::string place() const {
    if (path_.empty()) return "JSON /";
    std::string p = "JSON ";
    for (const Level& l : path_) {
      p += '/';
      if (l.array) {
        p += std::to_string(l.index);
      } else {
        for (const char c : printable(l.key, 64)) p += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
      }
    }
    return p;
  }

  const std::string& file_;
  std::vector<Level> path_;
};

}  // namespace

Json parse_json(const std::string& text, size_t from, size_t to, const std::string& file) {
  if (to - from >= 3 && text.compare(from, 3, "\xEF\xBB\xBF") == 0)
    throw Error(file + ": the JSON starts with a UTF-8 byte order mark, which glTF forbids (UTF-8 without BOM)");
  check_nesting(text, from, to, file);
  Json root;
  LocatingDomParser sax(root, file);
  Json::sax_parse(text.begin() + std::ptrdiff_t(from), text.begin() + std::ptrdiff_t(to), &sax);
  return root;
}

}  // namespace prism::render::gltf
