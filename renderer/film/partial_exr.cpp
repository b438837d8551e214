#include "renderer/film/partial_exr.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "renderer/base/exr_structure.h"
#include "common/error.h"

namespace prism::render {
namespace {

// X, Y, Z; for films with alpha (docs/compositing.md) A, the coverage;
// with a shadow catcher C, L, S: the samples that saw it, their lit and
// shadowed light.
const char* const kComponents[] = {"X", "Y", "Z", "A", "C", "L", "S"};
constexpr int kMaxComponents = 7;
int component_of(char c) {
  for (int k = 0; k < kMaxComponents; ++k)
    if (kComponents[k][0] == c) return k;
  return -1;
}
// Sum i of component c.
SampleSum component_sum(const SampleSums& s, size_t i, int c) {
  return c < 3 ? s.xyz[3 * i + size_t(c)] : c == 3 ? s.alpha[i] : s.catcher[3 * i + size_t(c - 4)];
}
const SampleSum kPartSumLimit = SampleSum(1) << 117;

// Partials are written and read in bands of about 64k pixels: the word
// planes of a band stay in cache, and no whole-image copy is allocated.
int band_rows(int width) { return std::max(1, 65536 / std::max(1, width)); }

// A slice origin for OpenEXR such that row y0 of the image lands at `plane`.
char* row_origin(uint32_t* plane, int y0, size_t row) {
  return reinterpret_cast<char*>(plane) - ptrdiff_t(y0) * ptrdiff_t(row * sizeof(uint32_t));
}

std::string channel(int c, int word) { return std::string("sum.") + kComponents[c] + "." + std::to_string(word); }

void set(Imf::Header& h, const char* key, const std::string& v) { h.insert(key, Imf::StringAttribute(v)); }

std::string get(const Imf::Header& h, const char* key, const std::string& path) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(key);
  if (!a) throw Error(path + ": not a prism partial render (no " + key + " attribute)");
  return a->value();
}

std::string get_optional(const Imf::Header& h, const char* key) {
  const auto* a = h.findTypedAttribute<Imf::StringAttribute>(key);
  return a ? a->value() : std::string();
}

}  // namespace

const char* build_arch() {
#ifdef PRISM_BUILD_ARCH
  return sizeof(PRISM_BUILD_ARCH) > 1 ? PRISM_BUILD_ARCH : "generic";
#else
  return "generic";
#endif
}

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

uint64_t hash_bytes(const void* data, size_t size, uint64_t seed) { return XXH64(data, size, seed); }

int sum_words(SampleSum v) {
  int words = 1;
  while (words < 4) {
    const SampleSum limit = SampleSum(1) << (32 * words - 1);
    if (v >= -limit && v < limit) break;
    ++words;
  }
  return words;
}

void write_partial_exr(const std::string& path, const PartialHeader& hd, const SampleSums& sums) {
  const int w = sums.width, h = sums.height;
  const size_t n = size_t(w) * size_t(h);
  Imf::Header header(w, h);
  // No compression: the low words of the sums are noise that no codec
  // shrinks, and the words a component does not need are not stored at
  // all; reading uncompressed planes is what keeps a merge at memory speed.
  header.compression() = Imf::NO_COMPRESSION;
  set(header, "prism:partial", "1");
  set(header, "prism:seed", std::to_string(hd.seed));
  set(header, "prism:samples", std::to_string(hd.first) + ":" + std::to_string(hd.end));
  set(header, "prism:spp", std::to_string(hd.spp));
  set(header, "prism:scene_hash", hd.scene_hash);
  set(header, "prism:options", hd.options);
  set(header, "prism:options_hash", hd.options_hash);
  if (!hd.build.empty()) set(header, "prism:build_arch", hd.build);
  if (!hd.key_mask.empty()) {
    std::string runs;
    unsigned char value = 0;
    size_t run = 0;
    for (unsigned char m : hd.key_mask) {
      if ((m != 0) != (value != 0)) runs += std::to_string(run) + ",", run = 0, value = !value;
      ++run;
    }
    set(header, "prism:key_mask", runs + std::to_string(run));
  }
  const bool alpha = !sums.alpha.empty(), catcher = alpha && !sums.catcher.empty();
  int words[kMaxComponents] = {1, 1, 1, alpha ? 1 : 0, catcher ? 1 : 0, catcher ? 1 : 0, catcher ? 1 : 0};
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < kMaxComponents; ++c)
      if (words[c]) words[c] = std::max(words[c], sum_words(component_sum(sums, i, c)));
  int all_words = 0;
  for (int c = 0; c < kMaxComponents; ++c) all_words += words[c];
  for (int c = 0; c < kMaxComponents; ++c)
    for (int k = 0; k < words[c]; ++k) header.channels().insert(channel(c, k), Imf::Channel(Imf::UINT));
  // The words of each 128-bit sum, planar per channel, a band of about 64k
  // pixels at a time (no whole-image copy of the sums).
  const size_t row = size_t(w);
  const int band = band_rows(w);
  const size_t planes_per_band = row * size_t(band);
  std::vector<uint32_t> planes(planes_per_band * size_t(all_words));
  const std::string tmp = path + ".tmp";
  try {
    Imf::OutputFile file(tmp.c_str(), header);
    for (int y0 = 0; y0 < h; y0 += band) {
      const int y1 = std::min(h, y0 + band);
      const size_t first = row * size_t(y0), count = row * size_t(y1 - y0);
      Imf::FrameBuffer fb;
      uint32_t* plane = planes.data();
      for (int c = 0; c < kMaxComponents; ++c)
        for (int k = 0; k < words[c]; ++k, plane += planes_per_band) {
          for (size_t i = 0; i < count; ++i)
            plane[i] = uint32_t(static_cast<unsigned __int128>(component_sum(sums, first + i, c)) >> (32 * k));
          fb.insert(channel(c, k),
                    Imf::Slice(Imf::UINT, row_origin(plane, y0, row), sizeof(uint32_t), sizeof(uint32_t) * row));
        }
      file.setFrameBuffer(fb);
      file.writePixels(y1 - y0);
    }
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(path + ": cannot write (" + std::string(e.what()).substr(0, 200) + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot write (" + ec.message() + ")");
}

namespace {

PartialHeader parse_header(const Imf::Header& h, const std::string& path) {
  if (get(h, "prism:partial", path) != "1") throw Error(path + ": not a prism partial render");
  PartialHeader hd;
  try {
    hd.seed = std::stoull(get(h, "prism:seed", path));
    hd.spp = std::stoi(get(h, "prism:spp", path));
  } catch (const std::logic_error&) {
    throw Error(path + ": bad prism:seed or prism:spp attribute");
  }
  if (std::sscanf(get(h, "prism:samples", path).c_str(), "%d:%d", &hd.first, &hd.end) != 2 || hd.first < 0 ||
      hd.end <= hd.first)
    throw Error(path + ": bad prism:samples attribute");
  if (hd.end > hd.spp) throw Error(path + ": sample range ends after the render's " + std::to_string(hd.spp) + " spp");
  hd.scene_hash = get(h, "prism:scene_hash", path);
  hd.options = get(h, "prism:options", path);
  hd.options_hash = get(h, "prism:options_hash", path);
  hd.build = get_optional(h, "prism:build_arch");
  const Imath::Box2i dw = h.dataWindow();
  const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, ht = int64_t(dw.max.y) - dw.min.y + 1;
  if (dw.min.x != 0 || dw.min.y != 0 || w <= 0 || ht <= 0 || w > 32768 || ht > 32768)
    throw Error(path + ": unexpected data window");
  hd.width = int(w), hd.height = int(ht);
  const std::string runs = get_optional(h, "prism:key_mask");
  if (!runs.empty()) {
    const size_t pixels = size_t(hd.width) * size_t(hd.height);
    unsigned char value = 0;
    for (size_t i = 0; i < runs.size();) {
      char* end = nullptr;
      const unsigned long long n = std::strtoull(runs.c_str() + i, &end, 10);
      const size_t used = size_t(end - (runs.c_str() + i));
      if (used == 0 || n > pixels - hd.key_mask.size()) throw Error(path + ": bad prism:key_mask attribute");
      hd.key_mask.insert(hd.key_mask.end(), size_t(n), value);
      value = !value;
      i += used;
      if (i < runs.size() && runs[i++] != ',') throw Error(path + ": bad prism:key_mask attribute");
    }
    if (hd.key_mask.size() != pixels) throw Error(path + ": bad prism:key_mask attribute");
  }
  return hd;
}

// One open partial, read a band of rows at a time: the word planes of a
// band stay in cache, and no whole-image buffer is allocated per part.
class SumReader {
 public:
  explicit SumReader(const std::string& path) : path_(path) {
    check_exr_structure(path);
    guarded([&] {
      file_ = std::make_unique<Imf::InputFile>(path.c_str());
      const Imf::Header& h = file_->header();
      header_ = parse_header(h, path);
      for (int c = 0; c < kMaxComponents; ++c) {
        while (words_[c] < 4 && h.channels().findChannel(channel(c, words_[c]))) ++words_[c];
        if (words_[c] == 0 && c < 3) throw Error(path + ": channel " + channel(c, 0) + " is missing");
      }
      if ((words_[4] > 0 || words_[5] > 0 || words_[6] > 0) && (!words_[3] || !words_[4] || !words_[5] || !words_[6]))
        throw Error(path + ": the shadow catcher's sums need channels sum.A, sum.C, sum.L and sum.S");
      for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
        bool known = false;
        for (int c = 0; c < kMaxComponents; ++c)
          for (int k = 0; k < words_[c]; ++k) known |= channel(c, k) == it.name();
        if (!known) throw Error(path + ": unexpected channel " + std::string(it.name()));
        if (it.channel().type != Imf::UINT || it.channel().xSampling != 1 || it.channel().ySampling != 1)
          throw Error(path + ": channel " + std::string(it.name()) + " is not a full-resolution UINT channel");
        const std::string name = it.name();
        order_.push_back({component_of(name[4]), name[6] - '0'});
      }
      // What prism writes: scanlines without compression, read raw below.
      raw_ = h.compression() == Imf::NO_COMPRESSION && !h.hasTileDescription();
    });
  }
  const PartialHeader& header() const { return header_; }
  bool has_alpha() const { return words_[3] > 0; }
  bool has_catcher() const { return words_[4] > 0; }

  // Hands the sums of rows [y0, y1) to add(index in the band, component, value).
  template <class Add>
  void read_rows(int y0, int y1, Add add) {
    guarded([&] {
      const size_t row = size_t(header_.width), count = row * size_t(y1 - y0);
      if (capacity_ < count) {
        int all = 0;
        for (int c = 0; c < kMaxComponents; ++c) all += words_[c];
        planes_.reset(new uint32_t[count * size_t(all)]);
        capacity_ = count;
      }
      uint32_t* plane = planes_.get();
      uint32_t* word[kMaxComponents][4] = {};
      for (int c = 0; c < kMaxComponents; ++c)
        for (int k = 0; k < words_[c]; ++k, plane += count) word[c][k] = plane;
      if (raw_) {
        // An uncompressed scanline chunk is the row of each channel in the
        // channel list's (alphabetical) order, little-endian like this
        // machine: copied straight into the planes, without OpenEXR's
        // per-pixel conversion (most of a merge's time otherwise).
        const size_t row_bytes = row * sizeof(uint32_t);
        for (int y = y0; y < y1; ++y) {
          const char* data = nullptr;
          int size = 0;
          file_->rawPixelData(y, data, size);
          if (size < 0 || size_t(size) != row_bytes * order_.size())
            throw Error(path_ + ": scanline " + std::to_string(y) + " has " + std::to_string(size) + " bytes, not " +
                        std::to_string(row_bytes * order_.size()));
          for (size_t j = 0; j < order_.size(); ++j)
            std::memcpy(word[order_[j].first][order_[j].second] + row * size_t(y - y0), data + j * row_bytes, row_bytes);
        }
      } else {
        Imf::FrameBuffer fb;
        for (int c = 0; c < kMaxComponents; ++c)
          for (int k = 0; k < words_[c]; ++k)
            fb.insert(channel(c, k), Imf::Slice(Imf::UINT, row_origin(word[c][k], y0, row), sizeof(uint32_t),
                                                sizeof(uint32_t) * row));
        file_->setFrameBuffer(fb);
        file_->readPixels(y0, y1 - 1);
      }
      for (int c = 0; c < kMaxComponents; ++c) {
        if (words_[c] == 0) continue;
        const int top = words_[c] - 1;
        for (size_t i = 0; i < count; ++i) {
          SampleSum v = SampleSum(int32_t(word[c][top][i]));  // the top word carries the sign
          for (int k = top - 1; k >= 0; --k)
            v = SampleSum(static_cast<unsigned __int128>(v) << 32) | SampleSum(word[c][k][i]);
          // A render's sums stay below 2^117 (sample_sums.h); a file claiming
          // more is not one of ours, and adding it could overflow.
          if (top == 3 && (v >= kPartSumLimit || v <= -kPartSumLimit))
            throw Error(path_ + ": a sum of channel " + channel(c, 0) + " is out of range");
          add(i, c, v);
        }
      }
    });
  }

 private:
  template <class Body>
  void guarded(Body body) {
    try {
      body();
    } catch (const Error&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(path_ + ": not a readable prism partial render (" + std::string(e.what()).substr(0, 200) + ")");
    }
  }

  std::string path_;
  std::unique_ptr<Imf::InputFile> file_;
  PartialHeader header_;
  int words_[kMaxComponents] = {0, 0, 0, 0, 0, 0, 0};
  std::vector<std::pair<int, int>> order_;  // (component, word) of the file's channels in order
  bool raw_ = false;
  std::unique_ptr<uint32_t[]> planes_;
  size_t capacity_ = 0;
};

}  // namespace

PartialHeader read_partial_header(const std::string& path) { return SumReader(path).header(); }

Partial read_partial_exr(const std::string& path) {
  SumReader reader(path);
  Partial p;
  p.header = reader.header();
  p.sums = SampleSums(p.header.width, p.header.height);
  if (reader.has_alpha()) p.sums.alpha.assign(size_t(p.header.width) * size_t(p.header.height), 0);
  if (reader.has_catcher()) p.sums.catcher.assign(size_t(p.header.width) * size_t(p.header.height) * 3, 0);
  const size_t row = size_t(p.header.width);
  const int band = band_rows(p.header.width);
  for (int y = 0; y < p.header.height; y += band) {
    const int y1 = std::min(p.header.height, y + band);
    reader.read_rows(y, y1, [&](size_t i, int c, SampleSum v) {
      if (c == 3) p.sums.alpha[row * size_t(y) + i] = v;
      else if (c > 3) p.sums.catcher[3 * (row * size_t(y) + i) + size_t(c - 4)] = v;
      else p.sums.xyz[3 * (row * size_t(y) + i) + size_t(c)] = v;
    });
  }
  return p;
}

Film merge_partials(const std::vector<std::string>& paths, int threads) {
  if (paths.empty()) throw Error("merge: no parts");
  const PartialHeader h0 = read_partial_header(paths[0]);
  const int w = h0.width, h = h0.height;
  const size_t row = size_t(w);
  // Bands of about 64k pixels, dealt to the threads in turn; each thread
  // opens every part once and, band by band, adds the parts' sums in
  // integers (exact, so in any order) and divides once into the film.
  const int band = band_rows(w);
  const int bands = (h + band - 1) / band;
  threads = std::clamp(threads, 1, bands);
  Film film(w, h);
  // Alpha when the first part has it; every part must then (their options agree).
  bool alpha = false, catcher = false;
  {
    const SumReader first(paths[0]);
    alpha = first.has_alpha(), catcher = first.has_catcher();
  }
  if (alpha) film.alpha.resize(row * size_t(h));
  std::vector<std::exception_ptr> failed(static_cast<size_t>(threads));
  auto work = [&](int t) {
    try {
      std::vector<SumReader> readers;
      readers.reserve(paths.size());
      for (const std::string& p : paths) {
        readers.emplace_back(p);
        const PartialHeader& hd = readers.back().header();
        if (hd.width != w || hd.height != h)
          throw Error(p + ": " + std::to_string(hd.width) + "x" + std::to_string(hd.height) + " pixels, not " +
                      std::to_string(w) + "x" + std::to_string(h) + " like " + paths[0]);
        if (readers.back().has_alpha() != alpha || readers.back().has_catcher() != catcher)
          throw Error(p + ": its alpha channels (sum.A, sum.C, ...) differ from " + paths[0] + "'s");
      }
      std::vector<SampleSum> acc(row * size_t(band) * 3), acc_a(alpha ? row * size_t(band) : 0),
          acc_c(catcher ? row * size_t(band) * 3 : 0);
      for (int b = t; b < bands; b += threads) {
        const int y0 = b * band, y1 = std::min(h, y0 + band);
        std::fill(acc.begin(), acc.end(), SampleSum(0));
        std::fill(acc_a.begin(), acc_a.end(), SampleSum(0));
        std::fill(acc_c.begin(), acc_c.end(), SampleSum(0));
        for (SumReader& r : readers)
          r.read_rows(y0, y1, [&](size_t i, int c, SampleSum v) {
            if (c == 3) acc_a[i] += v;
            else if (c > 3) acc_c[3 * i + size_t(c - 4)] += v;
            else acc[3 * i + size_t(c)] += v;
          });
        for (size_t i = 0; i < acc_a.size() && i < row * size_t(y1 - y0); ++i)
          film.alpha[row * size_t(y0) + i] =
              catcher ? pixel_alpha(from_fixed(acc_a[i]), from_fixed(acc_c[3 * i]), from_fixed(acc_c[3 * i + 1]),
                                    from_fixed(acc_c[3 * i + 2]), h0.spp)
                      : pixel_alpha(from_fixed(acc_a[i]), 0, 0, 0, h0.spp);
        float* out = film.xyz.data() + 3 * row * size_t(y0);
        const size_t n = 3 * row * size_t(y1 - y0);
        for (size_t i = 0; i < n; ++i) out[i] = float(from_fixed(acc[i]) / double(h0.spp));
      }
    } catch (...) {
      failed[size_t(t)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return film;
}

}  // namespace prism::render
