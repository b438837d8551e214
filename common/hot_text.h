#pragma once
// PRISM_HOT puts a function into the input section `.text.hot.prism`,
// which the GNU linker's default script places with the other
// `.text.hot.*` sections ahead of the rest of `.text`: the functions of a
// path vertex (trace, shade, surface_point, the BSDF, light and texture
// sampling, the cube lookup) then share a few pages and instruction-cache
// sets instead of lying up to 1.7 MB apart in link order
// (docs/measurements/performance.md, "session 6, the instruction cache"). The same operations, so the same images; the
// machine code differs a little, as GCC does not split a function with a
// section attribute into hot and cold parts.
//
// Only on ordinary (non-inline, non-template) function definitions: an
// inline, template or in-class function put into the same named section as
// an ordinary one is a "section type conflict" in a translation unit, and
// the sanitizer build joins 12 sources into one (tools/setup.sh).
// (radiance() inlines the hot instantiation of the trace template.)
#define PRISM_HOT __attribute__((section(".text.hot.prism")))
