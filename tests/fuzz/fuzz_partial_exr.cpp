// libFuzzer target: the partial-render reader and the merge
// (renderer/film/partial_exr.h read_partial_header, read_partial_exr,
// merge_partials; renderer/job/render_options.h job_from_image_options, which
// `prism merge` applies to the header's option string). The input is written
// as a .exr file. A header whose range covers all its samples is merged on
// its own, as `prism merge PART.exr` does after checking the headers.
// prism::Error is the expected outcome for bad input; anything else (a
// crash, a sanitizer report, another exception) is a finding.
#include <cstdint>

#include "common/error.h"
#include "fuzz_input_file.h"
#include "renderer/film/partial_exr.h"
#include "renderer/job/render_options.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const prism_fuzz::InputFile file("fuzz_partial_exr", "part.exr", data, size);
  try {
    const prism::render::PartialHeader h = prism::render::read_partial_header(file.path());
    try {
      (void)prism::render::job_from_image_options(h.options);
    } catch (const prism::Error&) {
    }
    const prism::render::Partial p = prism::render::read_partial_exr(file.path());
    (void)p;
    if (h.first == 0 && h.end == h.spp) {
      const prism::render::Film film = prism::render::merge_partials({file.path()}, 1);
      (void)film;
    }
  } catch (const prism::Error&) {
  }
  return 0;
}
