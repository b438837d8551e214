#pragma once
// PRISM_HOT puts a function into the `.text.hot` input section, which the
// GNU linker's default script places together ahead of the rest of
// `.text`: the functions of a path vertex (trace, shade, surface_point,
// the BSDF, light and texture sampling, the cube lookup) then share a few
// pages and instruction-cache sets instead of lying 1.7 MB apart in link
// order. Bitwise the same code, laid out differently (renderer/README.md,
// "Scenes lit as before": 3% on DamagedHelmet). Only for functions with
// external or internal linkage: a template instantiation keeps its own
// COMDAT section, so radiance() inlines the hot one.
#define PRISM_HOT __attribute__((section(".text.hot.prism")))
