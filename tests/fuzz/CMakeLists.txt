# libFuzzer targets (configure with -DPRISM_FUZZ=ON and clang, e.g.
# `cmake --preset fuzz`, or the sanitizer stage of `tools/setup.sh test`):
# fuzz_gltf (renderer/gltf/loader.h load_gltf), fuzz_spectra_csv
# (parse_spectra_csv), fuzz_cube (SigmoidCube::decode and MomentCube::decode),
# fuzz_partial_exr (read_partial_header/exr, merge_partials, the header's
# options), fuzz_spectral_exr (read_spectral_exr, `spectrum-at`), fuzz_env_map
# (read_environment_image for .exr and .hdr, EnvironmentMap). ctest label `fuzz`: a fixed-time run of each from its
# committed seed corpus (corpus/<target>/, which also holds every crash ever
# found as a regression input). New inputs go to the build tree, never into
# the committed corpus; crashes to ${CMAKE_CURRENT_BINARY_DIR}/artifacts/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PRISM_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++-14")
endif()
# 20 s each (30 until 2026-12-22): the CI budget (docs/measurements/ci-timing.md).
set(PRISM_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")

function(prism_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  add_test(NAME fuzz.${name}
           COMMAND ${name} -seed=1 -max_total_time=${PRISM_FUZZ_SECONDS} -timeout=30 -rss_limit_mb=2048
                   -max_len=65536 -print_final_stats=1 ${dict}
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}- ${work} ${seeds})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

prism_fuzzer(fuzz_gltf prism_renderer prism_uplift)
prism_fuzzer(fuzz_spectra_csv prism_uplift)
prism_fuzzer(fuzz_cube prism_uplift PkgConfig::XXHASH)
prism_fuzzer(fuzz_partial_exr prism_renderer prism_uplift)
prism_fuzzer(fuzz_spectral_exr prism_renderer prism_uplift)
prism_fuzzer(fuzz_env_map prism_renderer prism_uplift)
