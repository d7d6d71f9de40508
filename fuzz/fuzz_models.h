#ifndef MIRAGE_FUZZ_FUZZ_MODELS_H_
#define MIRAGE_FUZZ_FUZZ_MODELS_H_

#include <cstdlib>
#include <string>

namespace mirage::fuzz {

// The models folder the harnesses load the shipped planners from: $MIRAGE_MODELS_DIR, else the
// source tree's models/ (compiled in).
inline std::string ModelsDir() {
  const char* env = std::getenv("MIRAGE_MODELS_DIR");
  return env != nullptr && *env != '\0' ? env : MIRAGE_SOURCE_DIR "/models";
}

}  // namespace mirage::fuzz

#endif  // MIRAGE_FUZZ_FUZZ_MODELS_H_
