#pragma once
// Whether this test binary runs under AddressSanitizer (tools/setup.sh's
// second stage): some uplift cases fit smaller inputs there, the release
// stage keeps the full ones. gcc defines __SANITIZE_ADDRESS__; clang (the
// CI's sanitizer compiler) only answers __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define PRISM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PRISM_TEST_ASAN 1
#endif
#endif

namespace prism::test {
#ifdef PRISM_TEST_ASAN
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
}  // namespace prism::test
