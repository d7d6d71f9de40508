#ifndef MIRAGE_CORE_COMMON_VERSION_H_
#define MIRAGE_CORE_COMMON_VERSION_H_

namespace mirage {

// The Mirage release this code is; written into model files as provenance.
inline constexpr const char* kMirageVersion = "0.1.0";

}  // namespace mirage

#endif  // MIRAGE_CORE_COMMON_VERSION_H_
