#pragma once
// The CI repeats the unit suite under AddressSanitizer and UndefinedBehaviorSanitizer
// (.ci/run, OILC_SANITIZE), where Eigen's inner loops run 10 to 27 times slower than in Release
// (CI of 2026-12-20: a 3.1 s noise test took 85 s, the two every-key contract tests 11 min
// each). Tests that repeat the same numerics over many configurations, or many processes of the
// same parsing, would then take most of the CI's hour. Under the sanitizers such a test runs on
// a sample (kSanitizedBuild) or not at all (OILC_RELEASE_ONLY); the Release suite runs it whole,
// and the code it reaches is still run under the sanitizers by the shorter tests of its module
// (docs/testing.md, "Under the sanitizers").
#include <gtest/gtest.h>

namespace oilc::testing_support {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang
#define OILC_TEST_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(OILC_TEST_UNDER_ASAN)  // GCC, clang
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

}  // namespace oilc::testing_support

/// In a test body: under the sanitizers, skip the test (reported as skipped, with `why`).
#define OILC_RELEASE_ONLY(why)                                                                     \
  do {                                                                                             \
    if (::oilc::testing_support::kSanitizedBuild) GTEST_SKIP() << "Release suite only: " << (why); \
  } while (false)
