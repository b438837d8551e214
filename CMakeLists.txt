cmake_minimum_required(VERSION 3.22)
project(prism VERSION 0.1.0 LANGUAGES C CXX ASM)

# Release unless the user asks otherwise: fitting cubes and rendering are
# unusably slow without optimisation.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PRISM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PRISM_BUILD_TESTS "Build the doctest suite" ON)
option(PRISM_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(PRISM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; ctest label fuzz)" OFF)
option(PRISM_BUILD_PYTHON "Build the Python module (python/, pybind11; not in sanitizer or fuzz trees)" ON)

add_compile_options(-Wall -Wextra)

# Instruction set. "auto" compiles for x86-64-v3 (AVX2, FMA, BMI2: Intel
# Haswell, AMD Zen and later) when the building machine runs it: the
# renderer's shading, uplift and light-BVH arithmetic then contracts to FMA
# and vectorises 8 wide, ~8% less time per sample on DamagedHelmet
# (docs/measurements/performance.md, "session 10, the instruction set").
# Otherwise, and with -DPRISM_ARCH=x86-64, the generic target of Debian's
# compiler. `prism` refuses to start on a CPU that lacks what it was
# compiled for (tools/cpu_guard.cpp), e.g. an older render node of a farm.
set(PRISM_ARCH "auto" CACHE STRING "-march for the build: auto (x86-64-v3 if this machine runs it), or a GCC -march value")
set(PRISM_MARCH "")
if(PRISM_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                          PRISM_HOST_RUNS_X86_64_V3)
    unset(CMAKE_REQUIRED_FLAGS)
    if(PRISM_HOST_RUNS_X86_64_V3)
      set(PRISM_MARCH "x86-64-v3")
    endif()
  endif()
elseif(PRISM_ARCH)
  set(PRISM_MARCH "${PRISM_ARCH}")
endif()
if(PRISM_MARCH)
  add_compile_options(-march=${PRISM_MARCH})
  message(STATUS "prism: compiling for -march=${PRISM_MARCH}")
else()
  message(STATUS "prism: compiling for the compiler's default instruction set")
endif()
if(PRISM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PRISM_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# --- Dependencies: Debian 12 packages only (README lists the apt line) -------
find_package(embree 3 REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(Imath REQUIRED)
find_package(Ceres REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(doctest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
# Animated WebP for turntables (libwebp-dev ships libwebpmux).
pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)
# The PNG preview through an OpenColorIO config (libopencolorio-dev).
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)

add_subdirectory(common)
add_subdirectory(uplift)
add_subdirectory(renderer)
add_subdirectory(tools)
if(PRISM_BUILD_PYTHON AND NOT PRISM_SANITIZE AND NOT PRISM_FUZZ)
  add_subdirectory(python)
endif()
if(PRISM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PRISM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
