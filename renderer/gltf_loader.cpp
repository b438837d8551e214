// glTF loading with tinygltf, then validation and conversion into Scene.
//
// tinygltf parses the JSON and reads buffers; we give it file-system
// callbacks that refuse paths outside the scene's folder and oversized
// files, and an image callback that only keeps the encoded bytes (we decode
// with stb ourselves, after checking sizes). Everything tinygltf does not
// check (accessor ranges, indices, node graphs, finite values) is checked
// here before any allocation that depends on it.
#include "renderer/gltf_loader.h"

#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "uplift/error.h"
#include "uplift/rgb_space.h"
#include "uplift/spectra_csv.h"

namespace fs = std::filesystem;

namespace prism::render {
namespace {

constexpr uint64_t kMaxFileBytes = uint64_t(2) << 30;    // any single file
constexpr size_t kMaxAccessorElements = size_t(1) << 28;  // 268M elements
constexpr size_t kMaxInstances = size_t(1) << 20;
constexpr int kMaxNodeDepth = 1000;

// ---------------------------------------------------------------------------
// File-system guard for tinygltf.

struct FsGuard {
  fs::path base;  // canonical scene folder
  std::string base_dir;  // base as tinygltf's search path
  bool allow_outside = false;
  std::string violation;  // first URI that left the folder

  bool inside(const fs::path& p) const {
    std::error_code ec;
    const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) return false;
    auto i = c.begin();
    for (auto b = base.begin(); b != base.end(); ++b, ++i)
      if (i == c.end() || *i != *b) return false;
    return true;
  }
  bool permitted(const std::string& p) {
    if (allow_outside || inside(p)) return true;
    if (violation.empty()) violation = p;
    return false;
  }
};

// ---------------------------------------------------------------------------
// URIs in error lines and the URI pre-check.

bool starts_with_ci(const std::string& s, const char* prefix) {
  for (size_t i = 0; prefix[i]; ++i)
    if (i >= s.size() || std::tolower(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  return true;
}

bool is_data_uri(const std::string& uri) { return starts_with_ci(uri, "data:"); }

// Printable, one line, at most `max` characters (control characters become '?').
std::string printable(const std::string& s, size_t max = 160) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += c < 0x20 || c == 0x7f ? '?' : char(c);
  }
  if (s.size() > max) out += "... (" + std::to_string(s.size()) + " characters)";
  return out;
}

// A URI as error lines show it: a data URI by its header and length (its
// payload can be megabytes), anything else quoted and cut to one line.
// Data URIs read "data URI '<header>,...' (N characters)", others "'<uri>'".
std::string describe_uri(const std::string& uri) {
  if (is_data_uri(uri)) {
    const size_t comma = uri.find(',');
    return "data URI '" + printable(uri.substr(0, std::min(comma, size_t(64))), 64) + ",...' (" +
           std::to_string(uri.size()) + " characters)";
  }
  return "'" + printable(uri) + "'";
}

// Replaces every data URI in a message (tinygltf quotes whole URIs) by its
// header, and the rest by its printable form.
std::string scrub_message(const std::string& msg) {
  std::string out;
  size_t i = 0;
  while (i < msg.size()) {
    const size_t d = msg.find("data:", i);
    if (d == std::string::npos) {
      out += msg.substr(i);
      break;
    }
    out += msg.substr(i, d - i);
    size_t e = d;
    while (e < msg.size() && !std::isspace(static_cast<unsigned char>(msg[e])) && msg[e] != '\'' && msg[e] != '"')
      ++e;
    const std::string uri = msg.substr(d, e - d);
    const size_t comma = uri.find(',');
    out += comma == std::string::npos || uri.size() <= 96
               ? uri
               : uri.substr(0, std::min(comma, size_t(64))) + ",...(" + std::to_string(uri.size()) + " characters)";
    i = e;
  }
  return printable(out, 400);
}

// %XX decoding, as tinygltf applies to external URIs before opening them.
std::string url_decode(const std::string& s) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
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
UriKind uri_kind(const std::string& p, std::string* local = nullptr) {
  if (!p.empty() && (p[0] == '/' || p[0] == '\\')) {
    if (local) *local = p;
    return UriKind::Absolute;
  }
  if (p.size() >= 2 && std::isalpha(static_cast<unsigned char>(p[0])) && p[1] == ':') {
    if (local) *local = p;  // a Windows drive path: absolute, never inside the folder here
    return UriKind::Absolute;
  }
  if (starts_with_ci(p, "file:")) {
    std::string rest = p.substr(5);
    if (rest.rfind("//", 0) == 0) {
      rest = rest.substr(2);
      const size_t slash = rest.find('/');
      rest = slash == std::string::npos ? std::string("/") : rest.substr(slash);  // drop the host
    }
    if (local) *local = rest;
    return UriKind::Absolute;
  }
  // Any other scheme (RFC 3986: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":").
  size_t i = 0;
  while (i < p.size() && (std::isalnum(static_cast<unsigned char>(p[i])) || p[i] == '+' || p[i] == '-' || p[i] == '.'))
    ++i;
  if (i >= 2 && i < p.size() && p[i] == ':' && std::isalpha(static_cast<unsigned char>(p[0]))) return UriKind::Remote;
  return UriKind::Relative;
}

// Decoded size of tinygltf's base64 payload: it stops at the first '=' or
// non-base64 character.
size_t base64_decoded_size(const std::string& uri, size_t from) {
  size_t n = 0;
  for (size_t i = from; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == '=' || !(std::isalnum(c) || c == '+' || c == '/')) break;
    ++n;
  }
  return n / 4 * 3 + (n % 4 > 1 ? n % 4 - 1 : 0);
}

bool fs_exists(const std::string& path, void* user) {
  auto* g = static_cast<FsGuard*>(user);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  return g->permitted(path);
}

// tinygltf joins every URI to a search path ("<folder>/" and "./"); an
// absolute reference (only reachable with --allow-outside-uris, the
// pre-check refuses it otherwise) is opened as the file it names.
std::string fs_expand(const std::string& path, void* user) {
  auto* g = static_cast<FsGuard*>(user);
  const std::string folder = !g->base_dir.empty() && g->base_dir.back() == '/' ? g->base_dir : g->base_dir + "/";
  for (const std::string& prefix : {folder, std::string("./")}) {
    if (path.size() <= prefix.size() || path.compare(0, prefix.size(), prefix) != 0) continue;
    std::string local;
    if (uri_kind(path.substr(prefix.size()), &local) == UriKind::Absolute) return local;
  }
  return path;
}

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
             void* user) {
  auto* g = static_cast<FsGuard*>(user);
  if (!g->permitted(path)) {
    if (err) *err = "outside the scene folder";
    return false;
  }
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) {
    if (err) *err = ec.message();
    return false;
  }
  if (size > kMaxFileBytes) {
    if (err) *err = "file larger than 2 GiB";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(size_t(size));
  if (size && !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    if (err) *err = "read error";
    return false;
  }
  return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not supported";
  return false;
}

// Keeps the encoded bytes of URI images; bufferView images are decoded from
// the validated bufferView later (tinygltf hands us an unchecked pointer).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  image->as_is = true;
  if (image->bufferView < 0 && bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

std::string first_line(const std::string& s) {
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line))
    if (!line.empty()) return line;
  return "unknown error";
}

bool looks_like_html(const std::string& bytes) {
  size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  std::string head = bytes.substr(i, 64);
  for (char& c : head) c = char(std::tolower(static_cast<unsigned char>(c)));
  return head.rfind("<!doctype", 0) == 0 || head.rfind("<html", 0) == 0 || head.rfind("<?xml", 0) == 0 ||
         head.rfind("<", 0) == 0;
}

uint32_t read_u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // glb is little-endian, as is every platform we build on
}

// GLB container checks that tinygltf 2.7 does only partly.
void check_glb(const std::string& bytes, const std::string& file) {
  if (bytes.size() < 20) throw Error(file + ": truncated binary glTF (" + std::to_string(bytes.size()) + " bytes)");
  const uint32_t version = read_u32(bytes, 4), length = read_u32(bytes, 8);
  if (version != 2) throw Error(file + ": binary glTF version " + std::to_string(version) + ", expected 2");
  if (length > bytes.size())
    throw Error(file + ": binary glTF header declares " + std::to_string(length) + " bytes but the file has " +
                std::to_string(bytes.size()));
  const uint64_t json_len = read_u32(bytes, 12);
  if (read_u32(bytes, 16) != 0x4E4F534A) throw Error(file + ": first GLB chunk is not JSON");
  if (20 + json_len > length) throw Error(file + ": GLB JSON chunk runs past the end of the file");
  uint64_t at = 20 + ((json_len + 3) & ~uint64_t(3));
  if (at + 8 <= length) {
    const uint64_t bin_len = read_u32(bytes, size_t(at));
    if (at + 8 + bin_len > length) throw Error(file + ": GLB BIN chunk runs past the end of the file");
  }
}

// Checks the URIs of buffers and images before tinygltf sees them, so that
// each problem is one line naming the buffer or image and never quoting a
// data URI's payload (tinygltf's own messages quote whole URIs): data URIs of
// a media type tinygltf does not decode, data URIs whose decoded size is not
// byteLength, remote URIs, and (unless allowed) absolute URIs and relative
// ones that leave the scene's folder. JSON that does not parse is left to
// tinygltf's error.
void precheck_uris(const std::string& json_text, const std::string& file, const FsGuard& guard) {
  const nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return;
  const std::string escape = " points outside the scene's folder (pass --allow-outside-uris to permit it)";
  for (const bool buffer : {true, false}) {
    const auto list = doc.find(buffer ? "buffers" : "images");
    if (list == doc.end() || !list->is_array()) continue;
    for (size_t i = 0; i < list->size(); ++i) {
      const nlohmann::json& o = (*list)[i];
      if (!o.is_object()) continue;
      const auto u = o.find("uri");
      if (u == o.end() || !u->is_string()) continue;
      const std::string& uri = u->get_ref<const std::string&>();
      const std::string what = file + ": " + (buffer ? "buffer " : "image ") + std::to_string(i) + ": ";
      if (is_data_uri(uri)) {
        if (!tinygltf::IsDataURI(uri))
          throw Error(what + "unsupported " + describe_uri(uri) +
                      ": data URIs must be base64 of application/octet-stream, application/gltf-buffer, "
                      "image/png, image/jpeg, image/bmp or image/gif");
        const auto bl = o.find("byteLength");
        if (buffer && bl != o.end() && bl->is_number_unsigned()) {
          const uint64_t want = bl->get<uint64_t>();
          const uint64_t have = base64_decoded_size(uri, uri.find(',') + 1);
          if (have != want)
            throw Error(what + "data URI holds " + std::to_string(have) + " bytes, byteLength says " +
                        std::to_string(want));
        }
        continue;
      }
      const std::string decoded = url_decode(uri);
      const std::string shown = "URI " + describe_uri(uri) + (decoded != uri ? " (decoded " + describe_uri(decoded) + ")" : "");
      switch (uri_kind(decoded)) {
        case UriKind::Remote:
          throw Error(what + shown + " is not a local file (prism reads files, not remote URIs)");
        case UriKind::Absolute:
          if (!guard.allow_outside) throw Error(what + shown + " is an absolute path and" + escape);
          break;
        case UriKind::Relative:
          if (!guard.allow_outside && !guard.inside(guard.base / decoded)) throw Error(what + shown + escape);
          break;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Conversion.

class Converter {
 public:
  Converter(const tinygltf::Model& m, const std::string& file, const LoadOptions& opt, Scene& out)
      : m_(m), file_(file), opt_(opt), s_(out) {}

  void run();

 private:
  [[noreturn]] void fail(const std::string& what) const { throw Error(file_ + ": " + what); }
  void warn(const std::string& what) { s_.warnings.push_back(file_ + ": " + what); }

  // Accessors ---------------------------------------------------------------
  struct Elements {
    std::vector<float> values;  // count × ncomp
    size_t count = 0;
    int ncomp = 0;
  };
  const unsigned char* view_bytes(int view, size_t offset, size_t elem, size_t stride, size_t count,
                                  const std::string& what) const;
  Elements read_accessor(int index, const std::string& what, std::initializer_list<int> types) const;
  std::vector<uint32_t> read_indices(int index, const std::string& what) const;

  // Pieces ------------------------------------------------------------------
  int convert_mesh(int index);
  void convert_primitive(const tinygltf::Primitive& p, const std::string& what, Mesh& mesh);
  void convert_materials();
  TextureSlot texture_slot(const tinygltf::TextureInfo& info, const std::string& what, bool colour);
  TextureSlot texture_slot(int index, int texcoord, const tinygltf::ExtensionMap& ext,
                           const std::string& what, bool colour);
  int image(int index, bool colour, const std::string& what);
  void decode_images();
  void check_node_graph();
  void visit(int node, const Mat4& parent, int depth);
  Mat4 local_transform(const tinygltf::Node& n, int index) const;

  const tinygltf::Model& m_;
  std::string file_;
  LoadOptions opt_;
  Scene& s_;
  std::map<int, int> mesh_map_;                    // glTF mesh -> Scene mesh
  std::map<std::pair<int, bool>, int> image_map_;  // (glTF image, colour) -> Scene image
  std::vector<int> camera_node_;                   // glTF camera -> placed?
  std::vector<CameraDesc> cameras_;
  std::vector<bool> camera_placed_;
  struct PendingImage {
    const unsigned char* bytes = nullptr;  // into the model's buffers / image bytes
    size_t size = 0;
    std::string what;
    const RgbSpace* space = nullptr;
  };
  std::vector<PendingImage> pending_;  // images to decode, in Scene::images order
};

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// One component as float, with the glTF normalisation rules.
float decode_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? float(*p) / 255.0f : float(*p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<int8_t>(*p);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? float(v) / 65535.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? float(double(v) / 4294967295.0) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return float(v);
    }
  }
  return 0;
}

uint32_t decode_index(const unsigned char* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    default: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// Returns a pointer to `count` elements of `elem` bytes every `stride` bytes
// starting `offset` bytes into bufferView `view`, after checking that all of
// them lie inside the view and the view inside its buffer.
const unsigned char* Converter::view_bytes(int view, size_t offset, size_t elem, size_t stride,
                                           size_t count, const std::string& what) const {
  if (view < 0 || size_t(view) >= m_.bufferViews.size())
    fail(what + ": bufferView " + std::to_string(view) + " does not exist (the file has " +
         std::to_string(m_.bufferViews.size()) + ")");
  const tinygltf::BufferView& bv = m_.bufferViews[size_t(view)];
  if (bv.buffer < 0 || size_t(bv.buffer) >= m_.buffers.size())
    fail("bufferView " + std::to_string(view) + ": buffer " + std::to_string(bv.buffer) + " does not exist");
  const tinygltf::Buffer& buf = m_.buffers[size_t(bv.buffer)];
  if (buf.data.empty())
    fail("buffer " + std::to_string(bv.buffer) + " has no data" +
         (buf.uri.empty() ? std::string() : " (" + describe_uri(buf.uri) + " could not be read)"));
  const uint64_t size = buf.data.size();
  if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
    fail("bufferView " + std::to_string(view) + ": bytes [" + std::to_string(bv.byteOffset) + ", " +
         std::to_string(uint64_t(bv.byteOffset) + bv.byteLength) + ") exceed buffer " +
         std::to_string(bv.buffer) + " of " + std::to_string(size) + " bytes");
  if (count == 0) return buf.data.data() + bv.byteOffset;
  // Overflow-safe: count ≤ kMaxAccessorElements and stride ≤ 2^16, so the
  // product fits in 64 bits.
  const uint64_t need = uint64_t(offset) + uint64_t(stride) * (count - 1) + elem;
  if (uint64_t(offset) > bv.byteLength || need > bv.byteLength)
    fail(what + ": " + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes (stride " +
         std::to_string(stride) + ", offset " + std::to_string(offset) + ") need " + std::to_string(need) +
         " bytes but bufferView " + std::to_string(view) + " has " + std::to_string(bv.byteLength));
  return buf.data.data() + bv.byteOffset + offset;
}

Converter::Elements Converter::read_accessor(int index, const std::string& what0,
                                             std::initializer_list<int> types) const {
  const std::string what = what0 + " (accessor " + std::to_string(index) + ")";
  if (index < 0 || size_t(index) >= m_.accessors.size())
    fail(what0 + ": accessor " + std::to_string(index) + " does not exist (the file has " +
         std::to_string(m_.accessors.size()) + ")");
  const tinygltf::Accessor& a = m_.accessors[size_t(index)];
  const size_t csize = component_size(a.componentType);
  const int ncomp = type_components(a.type);
  if (!csize) fail(what + ": invalid componentType " + std::to_string(a.componentType));
  bool type_ok = false;
  for (int t : types) type_ok |= (t == a.type);
  if (!type_ok || !ncomp) fail(what + ": unexpected accessor type");
  if (a.count == 0) fail(what + ": count is 0");
  if (a.count > kMaxAccessorElements)
    fail(what + ": count " + std::to_string(a.count) + " exceeds the limit of " +
         std::to_string(kMaxAccessorElements) + " elements");
  const size_t elem = csize * size_t(ncomp);
  Elements e;
  e.count = a.count;
  e.ncomp = ncomp;
  if (a.bufferView >= 0) {
    size_t stride = elem;
    if (size_t(a.bufferView) < m_.bufferViews.size() && m_.bufferViews[size_t(a.bufferView)].byteStride) {
      stride = m_.bufferViews[size_t(a.bufferView)].byteStride;
      if (stride < elem || stride > 252 || stride % csize)
        fail(what + ": byteStride " + std::to_string(stride) + " is invalid for " + std::to_string(elem) +
             "-byte elements");
    }
    const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, elem, stride, a.count, what);
    e.values.resize(a.count * size_t(ncomp));
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < ncomp; ++c)
        e.values[i * size_t(ncomp) + size_t(c)] =
            decode_component(p + i * stride + size_t(c) * csize, a.componentType, a.normalized);
  } else if (!a.sparse.isSparse) {
    fail(what + ": has neither a bufferView nor sparse values");
  } else {
    e.values.assign(a.count * size_t(ncomp), 0.0f);  // spec: initialised to zeros
  }
  if (a.sparse.isSparse) {
    const size_t n = size_t(std::max(0, a.sparse.count));
    if (a.sparse.count <= 0 || n > a.count)
      fail(what + ": sparse count " + std::to_string(a.sparse.count) + " is not in [1, " +
           std::to_string(a.count) + "]");
    const int itype = a.sparse.indices.componentType;
    const size_t isize = component_size(itype);
    if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(what + ": sparse indices have an invalid componentType");
    if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0)
      fail(what + ": negative sparse byteOffset");
    const unsigned char* ip = view_bytes(a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset),
                                         isize, isize, n, what + " sparse indices");
    const unsigned char* vp = view_bytes(a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset),
                                         elem, elem, n, what + " sparse values");
    for (size_t k = 0; k < n; ++k) {
      const uint32_t i = decode_index(ip + k * isize, itype);
      if (i >= a.count)
        fail(what + ": sparse index " + std::to_string(i) + " is not below count " + std::to_string(a.count));
      for (int c = 0; c < ncomp; ++c)
        e.values[size_t(i) * size_t(ncomp) + size_t(c)] =
            decode_component(vp + k * elem + size_t(c) * csize, a.componentType, a.normalized);
    }
  }
  return e;
}

std::vector<uint32_t> Converter::read_indices(int index, const std::string& what0) const {
  const std::string what = what0 + " (accessor " + std::to_string(index) + ")";
  if (index < 0 || size_t(index) >= m_.accessors.size())
    fail(what0 + ": accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = m_.accessors[size_t(index)];
  const int t = a.componentType;
  if (a.type != TINYGLTF_TYPE_SCALAR ||
      (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
    fail(what + ": indices must be unsigned byte, short or int scalars");
  if (a.count > kMaxAccessorElements)
    fail(what + ": count " + std::to_string(a.count) + " exceeds the limit of " +
         std::to_string(kMaxAccessorElements) + " elements");
  if (a.sparse.isSparse) {
    // Rare for indices; go through the generic path (exact for < 2^24).
    Elements e = read_accessor(index, what0, {TINYGLTF_TYPE_SCALAR});
    std::vector<uint32_t> out(e.count);
    for (size_t i = 0; i < e.count; ++i) out[i] = uint32_t(e.values[i]);
    return out;
  }
  const size_t csize = component_size(t);
  size_t stride = csize;
  if (a.bufferView >= 0 && size_t(a.bufferView) < m_.bufferViews.size() &&
      m_.bufferViews[size_t(a.bufferView)].byteStride)
    stride = m_.bufferViews[size_t(a.bufferView)].byteStride;
  if (stride < csize || stride % csize) fail(what + ": invalid byteStride for indices");
  const unsigned char* p = view_bytes(a.bufferView, a.byteOffset, csize, stride, a.count, what);
  std::vector<uint32_t> out(a.count);
  for (size_t i = 0; i < a.count; ++i) out[i] = decode_index(p + i * stride, t);
  return out;
}

// ---------------------------------------------------------------------------
// Meshes.

// Per-vertex tangents from UV derivatives (Lengyel's method), accumulated
// over adjacent triangles, then orthogonalised against the normal; w is the
// bitangent's handedness as glTF stores it.
void generate_tangents(MeshPrimitive& p, int uvset) {
  const auto& uv = p.uv[uvset];
  std::vector<Vec3f> tan(p.positions.size()), bit(p.positions.size());
  for (size_t t = 0; t < p.triangle_count(); ++t) {
    const uint32_t i0 = p.indices[3 * t], i1 = p.indices[3 * t + 1], i2 = p.indices[3 * t + 2];
    const Vec3f e1 = p.positions[i1] - p.positions[i0], e2 = p.positions[i2] - p.positions[i0];
    const float du1 = uv[i1].x - uv[i0].x, dv1 = uv[i1].y - uv[i0].y;
    const float du2 = uv[i2].x - uv[i0].x, dv2 = uv[i2].y - uv[i0].y;
    const float det = du1 * dv2 - du2 * dv1;
    if (!(std::abs(det) > 1e-20f)) continue;
    const float r = 1.0f / det;
    const Vec3f tv = (e1 * dv2 - e2 * dv1) * r, bv = (e2 * du1 - e1 * du2) * r;
    if (!finite(tv) || !finite(bv)) continue;
    for (uint32_t i : {i0, i1, i2}) tan[i] += tv, bit[i] += bv;
  }
  p.tangents.resize(p.positions.size());
  for (size_t i = 0; i < p.positions.size(); ++i) {
    const Vec3f n = p.normals[i];
    Vec3f t = tan[i] - n * dot(n, tan[i]);
    if (!(length(t) > 1e-12f)) t = Frame::from_normal(n).s;
    t = normalize(t);
    const float w = dot(cross(n, t), bit[i]) < 0 ? -1.0f : 1.0f;
    p.tangents[i] = {t.x, t.y, t.z, w};
  }
}

void Converter::convert_primitive(const tinygltf::Primitive& p, const std::string& what, Mesh& mesh) {
  const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    warn(what + ": points and lines are not rendered; skipped");
    return;
  }
  auto pos_it = p.attributes.find("POSITION");
  if (pos_it == p.attributes.end()) fail(what + ": has no POSITION attribute");
  if (p.material >= 0 && size_t(p.material) >= m_.materials.size())
    fail(what + ": material " + std::to_string(p.material) + " does not exist");
  MeshPrimitive out;
  out.material = p.material;

  // The core spec allows only float positions (integer ones need
  // KHR_mesh_quantization, which prism does not support).
  if (pos_it->second >= 0 && size_t(pos_it->second) < m_.accessors.size() &&
      m_.accessors[size_t(pos_it->second)].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(what + " POSITION (accessor " + std::to_string(pos_it->second) +
         "): component type " + std::to_string(m_.accessors[size_t(pos_it->second)].componentType) +
         " is not FLOAT (5126), as glTF requires for positions");
  const Elements pos = read_accessor(pos_it->second, what + " POSITION", {TINYGLTF_TYPE_VEC3});
  const size_t n = pos.count;
  out.positions.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.positions[i] = {pos.values[3 * i], pos.values[3 * i + 1], pos.values[3 * i + 2]};
    if (!finite(out.positions[i]))
      fail(what + " POSITION (accessor " + std::to_string(pos_it->second) + "): vertex " + std::to_string(i) +
           " is not finite (NaN or Inf)");
    mesh.bounds.extend(out.positions[i]);
  }
  auto attribute = [&](const char* name, std::initializer_list<int> types) -> Elements {
    auto it = p.attributes.find(name);
    if (it == p.attributes.end()) return {};
    Elements e = read_accessor(it->second, what + " " + name, types);
    if (e.count != n)
      fail(what + " " + name + ": " + std::to_string(e.count) + " elements but POSITION has " + std::to_string(n));
    for (float v : e.values)
      if (!std::isfinite(v)) fail(what + " " + name + ": contains a NaN or Inf");
    return e;
  };
  if (Elements e = attribute("NORMAL", {TINYGLTF_TYPE_VEC3}); e.count) {
    out.normals.resize(n);
    for (size_t i = 0; i < n; ++i)
      out.normals[i] = normalize({e.values[3 * i], e.values[3 * i + 1], e.values[3 * i + 2]});
  }
  if (Elements e = attribute("TANGENT", {TINYGLTF_TYPE_VEC4}); e.count && !out.normals.empty()) {
    out.tangents.resize(n);
    for (size_t i = 0; i < n; ++i)
      out.tangents[i] = {e.values[4 * i], e.values[4 * i + 1], e.values[4 * i + 2], e.values[4 * i + 3] < 0 ? -1.f : 1.f};
  }
  for (int set = 0; set < 2; ++set) {
    const std::string name = "TEXCOORD_" + std::to_string(set);
    if (Elements e = attribute(name.c_str(), {TINYGLTF_TYPE_VEC2}); e.count) {
      out.uv[set].resize(n);
      for (size_t i = 0; i < n; ++i) out.uv[set][i] = {e.values[2 * i], e.values[2 * i + 1]};
    }
  }
  if (Elements e = attribute("COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}); e.count) {
    out.colors.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const float* v = &e.values[i * size_t(e.ncomp)];
      out.colors[i] = {v[0], v[1], v[2], e.ncomp == 4 ? v[3] : 1.0f};
    }
  }

  std::vector<uint32_t> idx;
  if (p.indices >= 0) {
    idx = read_indices(p.indices, what + " indices");
    for (size_t i = 0; i < idx.size(); ++i)
      if (idx[i] >= n)
        fail(what + " indices (accessor " + std::to_string(p.indices) + "): index " + std::to_string(idx[i]) +
             " at position " + std::to_string(i) + " is not below the vertex count " + std::to_string(n));
  } else {
    idx.resize(n);
    for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
  }
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3) warn(what + ": index count " + std::to_string(idx.size()) + " is not a multiple of 3; extra indices ignored");
    idx.resize(idx.size() / 3 * 3);
    out.indices = std::move(idx);
  } else if (idx.size() >= 3) {
    out.indices.reserve((idx.size() - 2) * 3);
    for (size_t i = 0; i + 2 < idx.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        // glTF: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
        out.indices.insert(out.indices.end(), {idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
      } else {
        out.indices.insert(out.indices.end(), {idx[i + 1], idx[i + 2], idx[0]});
      }
    }
  }
  if (out.indices.empty()) {
    warn(what + ": no triangles; skipped");
    return;
  }
  // Normal maps need tangents: generate them when the file has none.
  const Material& mat = s_.material(out.material);
  if (mat.normal_texture.valid()) {
    const int set = mat.normal_texture.texcoord;
    if (out.normals.empty() || out.uv[set].empty())
      warn(what + ": normal map ignored (needs NORMAL and TEXCOORD_" + std::to_string(set) + ")");
    else if (out.tangents.empty())
      generate_tangents(out, set);
  }
  mesh.primitives.push_back(std::move(out));
}

int Converter::convert_mesh(int index) {
  if (auto it = mesh_map_.find(index); it != mesh_map_.end()) return it->second;
  if (index < 0 || size_t(index) >= m_.meshes.size())
    fail("mesh " + std::to_string(index) + " does not exist (the file has " + std::to_string(m_.meshes.size()) + ")");
  const tinygltf::Mesh& gm = m_.meshes[size_t(index)];
  Mesh mesh;
  mesh.name = gm.name;
  for (size_t i = 0; i < gm.primitives.size(); ++i) {
    if (!gm.primitives[i].targets.empty() && i == 0) warn("mesh " + std::to_string(index) + ": morph targets ignored");
    convert_primitive(gm.primitives[i], "mesh " + std::to_string(index) + " primitive " + std::to_string(i), mesh);
  }
  const int ours = mesh.primitives.empty() ? -1 : int(s_.meshes.size());
  if (ours >= 0) s_.meshes.push_back(std::move(mesh));
  mesh_map_[index] = ours;
  return ours;
}

// ---------------------------------------------------------------------------
// Materials and textures.

double number(const tinygltf::Value& v, double fallback) {
  return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

int Converter::image(int index, bool colour, const std::string& what) {
  if (auto it = image_map_.find({index, colour}); it != image_map_.end()) return it->second;
  if (index < 0 || size_t(index) >= m_.images.size())
    fail(what + ": image " + std::to_string(index) + " does not exist");
  const tinygltf::Image& gi = m_.images[size_t(index)];
  const std::string iwhat = "image " + std::to_string(index) + (gi.uri.empty() || is_data_uri(gi.uri) ? "" : " '" + printable(gi.uri) + "'");
  const RgbSpace* space = colour ? (opt_.space ? opt_.space : &rgb_space(RgbSpaceId::SRGB)) : nullptr;
  PendingImage job;
  job.what = file_ + ": " + iwhat;
  job.space = space;
  if (gi.bufferView >= 0) {
    if (size_t(gi.bufferView) >= m_.bufferViews.size()) fail(iwhat + ": bufferView " + std::to_string(gi.bufferView) + " does not exist");
    const size_t len = m_.bufferViews[size_t(gi.bufferView)].byteLength;
    job.bytes = view_bytes(gi.bufferView, 0, len, len, 1, iwhat);
    job.size = len;
  } else if (!gi.image.empty()) {
    job.bytes = gi.image.data();
    job.size = gi.image.size();
  } else {
    fail(iwhat + ": cannot be read");
  }
  const int ours = int(s_.images.size());
  s_.images.emplace_back();
  pending_.push_back(job);
  image_map_[{index, colour}] = ours;
  return ours;
}

// Decodes every image the materials use, in parallel (they are independent
// and decoding dominates loading); the first failure in image order is
// reported, so the message does not depend on scheduling.
void Converter::decode_images() {
  std::vector<std::string> errors(pending_.size());
  tbb::parallel_for(size_t(0), pending_.size(), [&](size_t i) {
    try {
      s_.images[i] = decode_image(pending_[i].bytes, pending_[i].size, pending_[i].what, pending_[i].space);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (const std::string& e : errors)
    if (!e.empty()) throw Error(e);
  pending_.clear();
}

Wrap wrap_mode(int gl) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::Clamp;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::Mirror;
    default: return Wrap::Repeat;
  }
}

TextureSlot Converter::texture_slot(int index, int texcoord, const tinygltf::ExtensionMap& ext,
                                    const std::string& what, bool colour) {
  TextureSlot slot;
  if (index < 0) return slot;
  if (size_t(index) >= m_.textures.size())
    fail(what + ": texture " + std::to_string(index) + " does not exist (the file has " +
         std::to_string(m_.textures.size()) + ")");
  const tinygltf::Texture& t = m_.textures[size_t(index)];
  if (t.source < 0) {
    warn(what + ": texture " + std::to_string(index) + " has no source image (extension image formats are not supported); ignored");
    return slot;
  }
  slot.image = image(t.source, colour, what);
  if (t.sampler >= 0) {
    if (size_t(t.sampler) >= m_.samplers.size()) fail(what + ": sampler " + std::to_string(t.sampler) + " does not exist");
    const tinygltf::Sampler& s = m_.samplers[size_t(t.sampler)];
    slot.wrap_s = wrap_mode(s.wrapS);
    slot.wrap_t = wrap_mode(s.wrapT);
    slot.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
  }
  slot.texcoord = texcoord;
  if (auto it = ext.find("KHR_texture_transform"); it != ext.end() && it->second.IsObject()) {
    const tinygltf::Value& v = it->second;
    float ox = 0, oy = 0, rot = 0, sx = 1, sy = 1;
    if (v.Has("offset") && v.Get("offset").IsArray() && v.Get("offset").ArrayLen() == 2)
      ox = float(number(v.Get("offset").Get(0), 0)), oy = float(number(v.Get("offset").Get(1), 0));
    if (v.Has("scale") && v.Get("scale").IsArray() && v.Get("scale").ArrayLen() == 2)
      sx = float(number(v.Get("scale").Get(0), 1)), sy = float(number(v.Get("scale").Get(1), 1));
    if (v.Has("rotation")) rot = float(number(v.Get("rotation"), 0));
    if (v.Has("texCoord") && v.Get("texCoord").IsNumber()) slot.texcoord = int(number(v.Get("texCoord"), texcoord));
    // M = T * R * S with R = [cos sin; -sin cos] (the extension's definition).
    const float c = std::cos(rot), s = std::sin(rot);
    slot.transform.m[0] = c * sx, slot.transform.m[1] = s * sy, slot.transform.m[2] = ox;
    slot.transform.m[3] = -s * sx, slot.transform.m[4] = c * sy, slot.transform.m[5] = oy;
    slot.transform.identity = false;
  }
  if (slot.texcoord < 0 || slot.texcoord > 1) {
    warn(what + ": TEXCOORD_" + std::to_string(slot.texcoord) + " is not supported; using TEXCOORD_0");
    slot.texcoord = 0;
  }
  return slot;
}

TextureSlot Converter::texture_slot(const tinygltf::TextureInfo& info, const std::string& what, bool colour) {
  return texture_slot(info.index, info.texCoord, info.extensions, what, colour);
}

void Converter::convert_materials() {
  for (size_t i = 0; i < m_.materials.size(); ++i) {
    const tinygltf::Material& gm = m_.materials[i];
    const std::string what = "material " + std::to_string(i);
    Material mat;
    mat.name = gm.name;
    const auto& pbr = gm.pbrMetallicRoughness;
    for (size_t c = 0; c < 4 && c < pbr.baseColorFactor.size(); ++c) mat.base_color[c] = float(pbr.baseColorFactor[c]);
    mat.metallic = float(std::clamp(pbr.metallicFactor, 0.0, 1.0));
    mat.roughness = float(std::clamp(pbr.roughnessFactor, 0.0, 1.0));
    mat.base_color_texture = texture_slot(pbr.baseColorTexture, what + " baseColorTexture", true);
    mat.metallic_roughness_texture = texture_slot(pbr.metallicRoughnessTexture, what + " metallicRoughnessTexture", false);
    mat.normal_texture = texture_slot(gm.normalTexture.index, gm.normalTexture.texCoord, gm.normalTexture.extensions,
                                      what + " normalTexture", false);
    mat.normal_scale = float(gm.normalTexture.scale);
    double strength = 1;
    if (auto it = gm.extensions.find("KHR_materials_emissive_strength"); it != gm.extensions.end())
      strength = number(it->second.Get("emissiveStrength"), 1.0);
    for (size_t c = 0; c < 3 && c < gm.emissiveFactor.size(); ++c)
      mat.emissive[c] = float(std::max(0.0, gm.emissiveFactor[c] * strength));
    if (auto it = gm.extensions.find("KHR_materials_specular"); it != gm.extensions.end())
      mat.specular = float(std::clamp(number(it->second.Get("specularFactor"), 1.0), 0.0, 1.0));
    mat.emissive_texture = texture_slot(gm.emissiveTexture, what + " emissiveTexture", true);
    if (gm.alphaMode == "MASK")
      mat.alpha_mode = AlphaMode::Mask;
    else if (gm.alphaMode == "BLEND")
      mat.alpha_mode = AlphaMode::Blend;
    mat.alpha_cutoff = float(gm.alphaCutoff);
    mat.double_sided = gm.doubleSided;
    for (float v : mat.base_color)
      if (!std::isfinite(v)) fail(what + ": baseColorFactor is not finite");
    for (float v : mat.emissive)
      if (!std::isfinite(v)) fail(what + ": emissive factor is not finite");
    s_.materials.push_back(std::move(mat));
  }
}

// ---------------------------------------------------------------------------
// Nodes.

Mat4 Converter::local_transform(const tinygltf::Node& n, int index) const {
  auto check = [&](const std::vector<double>& v, size_t want, const char* name) {
    if (!v.empty() && v.size() != want) fail("node " + std::to_string(index) + ": " + name + " must have " + std::to_string(want) + " numbers");
    for (double d : v)
      if (!std::isfinite(d)) fail("node " + std::to_string(index) + ": " + name + " is not finite");
  };
  check(n.matrix, 16, "matrix");
  check(n.translation, 3, "translation");
  check(n.rotation, 4, "rotation");
  check(n.scale, 3, "scale");
  Mat4 m;
  if (n.matrix.size() == 16) {
    for (int i = 0; i < 16; ++i) m.m[i] = n.matrix[size_t(i)];
    return m;
  }
  if (n.translation.size() == 3) m = Mat4::translation(n.translation[0], n.translation[1], n.translation[2]);
  if (n.rotation.size() == 4) m = m * Mat4::rotation(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]);
  if (n.scale.size() == 3) m = m * Mat4::scale(n.scale[0], n.scale[1], n.scale[2]);
  return m;
}

// Rejects child indices out of range and cycles (iterative DFS: a hostile
// file may nest a million nodes).
void Converter::check_node_graph() {
  const size_t n = m_.nodes.size();
  std::vector<uint8_t> state(n, 0);  // 0 new, 1 on stack, 2 done
  for (size_t root = 0; root < n; ++root) {
    if (state[root]) continue;
    std::vector<std::pair<size_t, size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      const auto& children = m_.nodes[node].children;
      if (next == children.size()) {
        state[node] = 2;
        stack.pop_back();
        continue;
      }
      const int c = children[next++];
      if (c < 0 || size_t(c) >= n)
        fail("node " + std::to_string(node) + ": child " + std::to_string(c) + " does not exist");
      if (state[size_t(c)] == 1)
        fail("node " + std::to_string(c) + " is its own ancestor (recursive node hierarchy via node " +
             std::to_string(node) + ")");
      if (state[size_t(c)] == 0) {
        state[size_t(c)] = 1;
        stack.push_back({size_t(c), 0});
      }
    }
  }
}

void Converter::visit(int index, const Mat4& parent, int depth) {
  if (depth > kMaxNodeDepth) fail("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  const tinygltf::Node& n = m_.nodes[size_t(index)];
  const Mat4 world = parent * local_transform(n, index);
  if (n.mesh >= 0) {
    if (n.skin >= 0 && s_.warnings.size() < 100) warn("node " + std::to_string(index) + ": skinning ignored");
    const int mesh = convert_mesh(n.mesh);
    if (mesh >= 0) {
      if (s_.instances.size() >= kMaxInstances)
        fail("more than " + std::to_string(kMaxInstances) + " mesh instances");
      Instance inst;
      inst.mesh = mesh;
      inst.set_transform(world);
      s_.instances.push_back(inst);
    }
  }
  if (n.camera >= 0) {
    if (size_t(n.camera) >= m_.cameras.size()) fail("node " + std::to_string(index) + ": camera " + std::to_string(n.camera) + " does not exist");
    if (!camera_placed_[size_t(n.camera)]) {
      camera_placed_[size_t(n.camera)] = true;
      cameras_[size_t(n.camera)].to_world = world;
    }
  }
  if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
    const tinygltf::Value& v = it->second;
    const int li = v.Has("light") && v.Get("light").IsNumber() ? int(number(v.Get("light"), -1)) : -1;
    if (li < 0 || size_t(li) >= m_.lights.size())
      fail("node " + std::to_string(index) + ": KHR_lights_punctual light " + std::to_string(li) + " does not exist");
    const tinygltf::Light& gl = m_.lights[size_t(li)];
    PunctualLight L;
    if (gl.type == "directional")
      L.type = LightType::Directional;
    else if (gl.type == "spot")
      L.type = LightType::Spot;
    else if (gl.type == "point")
      L.type = LightType::Point;
    else
      fail("light " + std::to_string(li) + ": unknown type '" + gl.type + "'");
    for (size_t c = 0; c < 3 && c < gl.color.size(); ++c) L.color[c] = float(std::max(0.0, gl.color[c]));
    L.intensity = float(std::max(0.0, gl.intensity));
    L.range = std::isfinite(gl.range) && gl.range > 0 ? float(gl.range) : 0.0f;
    L.position = world.point({0, 0, 0});
    L.direction = normalize(world.vector({0, 0, -1}));
    L.cos_inner = float(std::cos(std::clamp(gl.spot.innerConeAngle, 0.0, 1.5707963)));
    L.cos_outer = float(std::cos(std::clamp(gl.spot.outerConeAngle, 0.0, 1.5707963)));
    if (!finite(L.position) || !std::isfinite(L.intensity)) fail("light " + std::to_string(li) + ": not finite");
    s_.lights.push_back(L);
  }
  for (int c : n.children) visit(c, world, depth + 1);
}

void Converter::run() {
  static const std::set<std::string> supported = {"KHR_texture_transform", "KHR_materials_emissive_strength",
                                                  "KHR_lights_punctual", "KHR_materials_specular"};
  for (const std::string& e : m_.extensionsRequired)
    if (!supported.count(e)) fail("requires the unsupported extension " + e);
  for (const std::string& e : m_.extensionsUsed)
    if (!supported.count(e)) warn("extension " + e + " is ignored");

  convert_materials();
  decode_images();
  check_node_graph();

  cameras_.resize(m_.cameras.size());
  camera_placed_.assign(m_.cameras.size(), false);
  for (size_t i = 0; i < m_.cameras.size(); ++i) {
    const tinygltf::Camera& gc = m_.cameras[i];
    CameraDesc& c = cameras_[i];
    c.name = gc.name.empty() ? "camera " + std::to_string(i) : gc.name;
    if (gc.type == "orthographic") {
      c.projection = Projection::Orthographic;
      c.xmag = float(std::abs(gc.orthographic.xmag));
      c.ymag = float(std::abs(gc.orthographic.ymag));
      c.znear = float(std::max(0.0, gc.orthographic.znear));
      if (!(c.xmag > 0) || !(c.ymag > 0) || !std::isfinite(c.xmag) || !std::isfinite(c.ymag))
        fail("camera " + std::to_string(i) + ": xmag and ymag must be non-zero");
    } else {
      c.projection = Projection::Perspective;
      c.yfov = float(gc.perspective.yfov);
      c.aspect = float(gc.perspective.aspectRatio);
      c.znear = float(gc.perspective.znear);
      if (!(c.yfov > 0 && c.yfov < 3.14159f)) fail("camera " + std::to_string(i) + ": yfov must be in (0, pi)");
      if (!std::isfinite(c.aspect) || c.aspect < 0) c.aspect = 0;
      if (!std::isfinite(c.znear) || c.znear < 0) c.znear = 0;
    }
  }

  int scene = opt_.scene >= 0 ? opt_.scene : std::max(0, m_.defaultScene);
  if (m_.scenes.empty()) {
    if (opt_.scene > 0) fail("has no scenes, so --scene " + std::to_string(opt_.scene) + " does not exist");
    // No scene: the spec allows it; render every root node.
    std::vector<bool> child(m_.nodes.size(), false);
    for (const auto& n : m_.nodes)
      for (int c : n.children) child[size_t(c)] = true;
    for (size_t i = 0; i < m_.nodes.size(); ++i)
      if (!child[i]) visit(int(i), Mat4{}, 0);
  } else {
    if (size_t(scene) >= m_.scenes.size())
      fail("scene " + std::to_string(scene) + " does not exist (the file has " + std::to_string(m_.scenes.size()) + ")");
    for (int root : m_.scenes[size_t(scene)].nodes) {
      if (root < 0 || size_t(root) >= m_.nodes.size()) fail("scene " + std::to_string(scene) + ": node " + std::to_string(root) + " does not exist");
      visit(root, Mat4{}, 0);
    }
  }
  for (size_t i = 0; i < cameras_.size(); ++i)
    if (camera_placed_[i]) s_.cameras.push_back(cameras_[i]);
    else {
      // Keep indices stable: an unplaced camera sits at the origin.
      s_.cameras.push_back(cameras_[i]);
      warn("camera " + std::to_string(i) + " is not placed by any node of the scene; it sits at the origin");
    }
  for (const Instance& inst : s_.instances) {
    const Bounds3f& b = s_.meshes[size_t(inst.mesh)].bounds;
    for (int k = 0; k < 8; ++k)
      s_.bounds.extend(inst.to_world.point({k & 1 ? b.hi.x : b.lo.x, k & 2 ? b.hi.y : b.lo.y, k & 4 ? b.hi.z : b.lo.z}));
  }
  if (!m_.animations.empty()) warn("animations are ignored");
}

}  // namespace

Scene load_gltf(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": no such file");
  const std::string bytes = read_text_file(path, size_t(kMaxFileBytes));
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (!glb) {
    if (looks_like_html(bytes))
      throw Error(path + ": not a glTF file (it looks like an HTML/XML page, perhaps a download error page)");
    if (ext == ".glb") throw Error(path + ": not a binary glTF file (no 'glTF' magic)");
    size_t i = 0;
    while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
    if (i == bytes.size() || bytes[i] != '{') throw Error(path + ": not a glTF file (expected a JSON object)");
  } else {
    check_glb(bytes, path);
  }
  if (bytes.size() > UINT32_MAX) throw Error(path + ": file larger than 4 GiB");

  FsGuard guard;
  guard.base = fs::weakly_canonical(fs::absolute(fs::path(path)).parent_path(), ec);
  guard.allow_outside = options.allow_outside_uris;
  const std::string base_dir = guard.base.string();
  guard.base_dir = base_dir;
  precheck_uris(glb ? bytes.substr(20, read_u32(bytes, 12)) : bytes, path, guard);
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fs_exists, &fs_expand, &fs_read, &fs_write, &guard});
  loader.SetImageLoader(&keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                           unsigned(bytes.size()), base_dir)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
  } catch (const std::exception& e) {
    throw Error(path + ": malformed glTF (" + scrub_message(e.what()) + ")");
  }
  if (!guard.violation.empty()) {
    std::error_code ec2;
    const std::string rel = fs::relative(guard.violation, guard.base, ec2).string();
    throw Error(path + ": URI '" + printable(rel.empty() ? guard.violation : rel) +
                "' points outside the scene's folder (pass --allow-outside-uris to permit it)");
  }
  if (!ok) throw Error(path + ": " + scrub_message(first_line(err)));
  // tinygltf only warns when an image file cannot be read.
  for (size_t i = 0; i < model.images.size(); ++i)
    if (model.images[i].bufferView < 0 && model.images[i].image.empty())
      throw Error(path + ": image " + std::to_string(i) + " " + describe_uri(model.images[i].uri) + " cannot be read");

  Scene scene;
  scene.source = path;
  Converter(model, path, options, scene).run();
  if (scene.instances.empty()) scene.warnings.push_back(path + ": the scene contains no triangles");
  return scene;
}

}  // namespace prism::render
