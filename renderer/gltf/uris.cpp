#include "renderer/gltf/uris.h"

#include <cctype>

#include "common/error.h"

namespace fs = std::filesystem;

namespace prism::render::gltf {
namespace {

bool starts_with_ci(const std::string& s, const char* prefix) {
  for (size_t i = 0; prefix[i]; ++i)
    if (i >= s.size() || std::tolower(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  return true;
}

// %XX decoding, as URIs are written (RFC 3986).
int hex_value(char c);

std::string url_decode(const std::string& s) {
  const auto hex = hex_value;
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += char(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// What a (percent-decoded) URI refers to. Absolute: "/x", "\x", "file:///x",
// "file://host/x", "file:/x", a Windows drive "C:\x" / "C:/x" (`local`
// receives the path to open); Remote: any other scheme (http:, ...);
// Relative: everything else, resolved against the scene's folder.
enum class UriKind { Relative, Absolute, Remote };
UriKind uri_kind(const std::string& p, std::string* local) {
  if (!p.empty() && (p[0] == '/' || p[0] == '\\')) {
    *local = p;
    return UriKind::Absolute;
  }
  if (p.size() >= 2 && std::isalpha(static_cast<unsigned char>(p[0])) && p[1] == ':') {
    *local = p;  // a Windows drive path: absolute, never inside the folder here
    return UriKind::Absolute;
  }
  if (starts_with_ci(p, "file:")) {
    std::string rest = p.substr(5);
    if (rest.rfind("//", 0) == 0) {
      rest = rest.substr(2);
      const size_t slash = rest.find('/');
      rest = slash == std::string::npos ? std::string("/") : rest.substr(slash);  // drop the host
    }
    *local = rest;
    return UriKind::Absolute;
  }
  // Any other scheme (RFC 3986: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":").
  size_t i = 0;
  while (i < p.size() && (std::isalnum(static_cast<unsigned char>(p[i])) || p[i] == '+' || p[i] == '-' || p[i] == '.'))
    ++i;
  if (i >= 2 && i < p.size() && p[i] == ':' && std::isalpha(static_cast<unsigned char>(p[0]))) return UriKind::Remote;
  *local = p;
  return UriKind::Relative;
}

int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+' || c == '-') return 62;  // '-' and '_': the URL-safe alphabet
  if (c == '/' || c == '_') return 63;
  return -1;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The payload of a data URI (RFC 2397: "data:[<mediatype>][;base64],<data>"):
// [from, from + digits) after the comma. With ";base64" the digits are base64
// (optional '=' padding); without it the payload is the bytes themselves,
// %XX-escaped where needed (RFC 3986 percent-encoding). Anything else is an
// error. `bytes`: the decoded size.
struct Payload {
  size_t from = 0, digits = 0, bytes = 0;
  bool base64 = true;
};
Payload payload(const std::string& uri, const std::string& what) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos) throw Error(what + ": malformed " + describe_uri(uri) + ": no ','");
  std::string header = uri.substr(5, comma - 5);
  for (char& c : header) c = char(std::tolower(static_cast<unsigned char>(c)));
  const size_t semi = header.rfind(";base64");
  Payload p;
  p.from = comma + 1;
  p.base64 = semi != std::string::npos && semi + 7 == header.size();
  if (!p.base64) {
    size_t escapes = 0;
    for (size_t i = p.from; i < uri.size(); ++i) {
      if (uri[i] != '%') continue;
      if (i + 2 >= uri.size() || hex_value(uri[i + 1]) < 0 || hex_value(uri[i + 2]) < 0)
        throw Error(what + ": " + describe_uri(uri) + " has a malformed percent escape (character " +
                    std::to_string(i - p.from) + " of the payload; '%' must be followed by two hex digits)");
      ++escapes;
      i += 2;
    }
    p.digits = uri.size() - p.from;
    p.bytes = p.digits - 2 * escapes;
    return p;
  }
  size_t i = p.from;
  while (i < uri.size() && base64_value(static_cast<unsigned char>(uri[i])) >= 0) ++i;
  p.digits = i - p.from;
  size_t pad = 0;
  while (i < uri.size() && uri[i] == '=') ++i, ++pad;
  if (i != uri.size() || pad > 2 || p.digits % 4 == 1)
    throw Error(what + ": " + describe_uri(uri) + " is not valid base64 (character " + std::to_string(i - p.from) +
                " of the payload)");
  p.bytes = p.digits / 4 * 3 + (p.digits % 4 ? p.digits % 4 - 1 : 0);
  return p;
}

}  // namespace

bool FsGuard::inside(const fs::path& p) const {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) return false;
  auto i = c.begin();
  for (auto b = base.begin(); b != base.end(); ++b, ++i)
    if (i == c.end() || *i != *b) return false;
  return true;
}

std::string printable(const std::string& s, size_t max) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += c < 0x20 || c == 0x7f ? '?' : char(c);
  }
  if (s.size() > max) out += "... (" + std::to_string(s.size()) + " characters)";
  return out;
}

bool is_data_uri(const std::string& uri) { return starts_with_ci(uri, "data:"); }

std::string describe_uri(const std::string& uri) {
  if (is_data_uri(uri)) {
    const size_t comma = uri.find(',');
    return "data URI '" + printable(uri.substr(0, std::min(comma, size_t(64))), 64) + ",...' (" +
           std::to_string(uri.size()) + " characters)";
  }
  std::string out = "'";  // built in place: GCC 12 warns (-Wrestrict) on "'" + string
  out += printable(uri);
  out += '\'';
  return out;
}

size_t data_uri_size(const std::string& uri, const std::string& what) { return payload(uri, what).bytes; }

DataUri decode_data_uri(const std::string& uri, const std::string& what) {
  const Payload p = payload(uri, what);
  DataUri out;
  const size_t semi = uri.find(';');
  out.media_type = uri.substr(5, std::min(semi, uri.find(',')) - 5);
  for (char& c : out.media_type) c = char(std::tolower(static_cast<unsigned char>(c)));
  out.bytes.reserve(p.bytes);
  if (!p.base64) {
    for (size_t i = p.from; i < uri.size(); ++i) {
      if (uri[i] == '%') {  // checked by payload(): two hex digits follow
        out.bytes.push_back(uint8_t(hex_value(uri[i + 1]) * 16 + hex_value(uri[i + 2])));
        i += 2;
      } else {
        out.bytes.push_back(uint8_t(uri[i]));
      }
    }
    return out;
  }
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = p.from; i < p.from + p.digits; ++i) {
    acc = (acc << 6) | uint32_t(base64_value(static_cast<unsigned char>(uri[i])));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.bytes.push_back(uint8_t(acc >> bits));
    }
  }
  return out;
}

fs::path resolve_uri(const FsGuard& guard, const std::string& uri, const std::string& what) {
  const std::string decoded = url_decode(uri);
  const std::string shown = "URI " + describe_uri(uri) + (decoded != uri ? " (decoded " + describe_uri(decoded) + ")" : "");
  const std::string escape = " points outside the scene's folder (pass --allow-outside-uris to permit it)";
  std::string local;
  switch (uri_kind(decoded, &local)) {
    case UriKind::Remote:
      throw Error(what + ": " + shown + " is not a local file (prism reads files, not remote URIs)");
    case UriKind::Absolute:
      if (!guard.allow_outside) throw Error(what + ": " + shown + " is an absolute path and" + escape);
      return fs::path(local);
    case UriKind::Relative:
      break;
  }
  const fs::path p = guard.base / fs::path(local);
  if (!guard.allow_outside && !guard.inside(p)) throw Error(what + ": " + shown + escape);
  return p;
}

}  // namespace prism::render::gltf
