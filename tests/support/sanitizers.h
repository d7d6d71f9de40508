#ifndef MIRAGE_TESTS_SUPPORT_SANITIZERS_H_
#define MIRAGE_TESTS_SUPPORT_SANITIZERS_H_

// Whether this build is sanitized (GCC defines __SANITIZE_ADDRESS__; clang 14 only answers
// __has_feature), and how much slower its programs run: the tests that time real processes
// scale their clocks by it.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MIRAGE_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MIRAGE_TEST_SANITIZED 1
#endif
#endif
#ifndef MIRAGE_TEST_SANITIZED
#define MIRAGE_TEST_SANITIZED 0
#endif

namespace mirage::testing {

inline constexpr bool kSanitized = MIRAGE_TEST_SANITIZED != 0;
inline constexpr int kSanitizerSlowdown = kSanitized ? 4 : 1;

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_SANITIZERS_H_
