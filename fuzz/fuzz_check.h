#ifndef MIRAGE_FUZZ_FUZZ_CHECK_H_
#define MIRAGE_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"

// A property a harness asserts about the code under test: on failure, says which and aborts,
// so that libFuzzer (or the standalone driver) reports the input as a finding.
#define FUZZ_CHECK(condition, ...)                                                            \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed: ", __FILE__, __LINE__, #condition); \
      std::fprintf(stderr, __VA_ARGS__);                                                      \
      std::fprintf(stderr, "\n");                                                             \
      std::abort();                                                                           \
    }                                                                                         \
  } while (false)

// A file loader's refusal must say the file is truncated or corrupt (DATA_LOSS) or foreign or
// inconsistent (INVALID_ARGUMENT); anything else is a finding.
inline void CheckFileRefusal(const absl::Status& s) {
  FUZZ_CHECK(
      s.code() == absl::StatusCode::kDataLoss || s.code() == absl::StatusCode::kInvalidArgument,
      "%s", s.ToString().c_str());
}

// With MIRAGE_FUZZ_VERBOSE set, harnesses say what became of each input (triage, and checking
// that a seed corpus reaches past validation).
inline bool FuzzVerbose() {
  static const bool verbose = std::getenv("MIRAGE_FUZZ_VERBOSE") != nullptr;
  return verbose;
}
#define FUZZ_LOG(...)                    \
  do {                                   \
    if (FuzzVerbose()) {                 \
      std::fprintf(stderr, __VA_ARGS__); \
      std::fprintf(stderr, "\n");        \
    }                                    \
  } while (false)

#endif  // MIRAGE_FUZZ_FUZZ_CHECK_H_
