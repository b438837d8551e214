#pragma once
// Partial renders (`prism render --samples A:B`): an OpenEXR holding the
// exact per-pixel sample sums of samples [A, B) (sample_sums.h: each 128-bit
// sum as UINT channels sum.X.0, sum.X.1, ..., little word first, as many
// words per component as its largest sum needs, the top word sign-extended;
// a part of 64 spp usually needs two) and what a merge
// must check: seed, sample range, total spp, resolution, a hash of the
// scene's bytes and a hash of every option that changes the image (the
// canonical option string itself is stored too, so a refusal can say which
// option differs). `prism merge` adds the sums of parts that tile [0, spp)
// and writes the image a single `prism render --spp spp` writes.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/film/film.h"
#include "renderer/film/sample_sums.h"

namespace prism::render {

struct PartialHeader {
  uint64_t seed = 0;
  int first = 0, end = 0;  // sample range [first, end)
  int spp = 0;             // samples of the whole render
  int width = 0, height = 0;
  std::string scene_hash;    // hex XXH64 of the scene's files
  std::string options;       // canonical "key=value;..." of every image-changing option
  std::string options_hash;  // hex XXH64 of `options`
  // The instruction set of the prism that rendered it (build_arch());
  // empty when the file does not say (written before it was recorded).
  std::string build;
  // The PNG preview's exposure-key mask (integrator/coverage.h), so the
  // merge's preview is the one `render --spp` writes: attribute
  // prism:key_mask, the lengths of alternating runs of 0 and 1 from the
  // first pixel ("3,5,2": 3 zeros, 5 ones, 2 zeros). Empty: none recorded.
  std::vector<unsigned char> key_mask;
};

// What this prism was compiled for ("x86-64-v3", or "generic" for the
// compiler's default): builds for different sets round differently (FMA),
// so their partials merge to a correct image but not bitwise the one
// either build renders alone.
const char* build_arch();

struct Partial {
  PartialHeader header;
  SampleSums sums;
};

std::string hex64(uint64_t v);
uint64_t hash_bytes(const void* data, size_t size, uint64_t seed = 0);

// Atomic (temporary file + rename), like every output.
void write_partial_exr(const std::string& path, const PartialHeader& header, const SampleSums& sums);
// Throws prism::Error "<path>: ..." for a file that is not a prism partial
// or is inconsistent (sizes, range, missing channels).
Partial read_partial_exr(const std::string& path);
// The header alone (no pixels are read).
PartialHeader read_partial_header(const std::string& path);
// The film of parts that tile [0, spp) (the caller checks that from their
// headers): every pixel's sums added over the parts, divided by the spp of
// the first part's header. Streams the parts band by band on `threads`
// threads; memory is the film plus a band per thread.
Film merge_partials(const std::vector<std::string>& paths, int threads);

// The 32-bit words a sum needs as two's complement (1..4).
int sum_words(SampleSum v);

}  // namespace prism::render
