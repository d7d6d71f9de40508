#ifndef MIRAGE_TESTS_SUPPORT_TEMP_DIR_H_
#define MIRAGE_TESTS_SUPPORT_TEMP_DIR_H_

#include <cstring>
#include <string>
#include <vector>

namespace mirage::testing {

// A fresh directory under the test temp dir, unique per test and process, removed with its
// contents when the test ends.
class ScopedTestDir {
 public:
  ScopedTestDir();
  ~ScopedTestDir();
  ScopedTestDir(const ScopedTestDir&) = delete;
  ScopedTestDir& operator=(const ScopedTestDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  void Remove() const;
  std::string path_;
};

// The names in 'dir' (without "." and ".."), in directory order; empty if it cannot be read.
std::vector<std::string> ListDir(const std::string& dir);

// Overwrites sizeof(T) bytes of '*s' at 'offset' with 'v' (for patching encoded files).
template <typename T>
void Store(std::string* s, size_t offset, T v) {
  std::memcpy(s->data() + offset, &v, sizeof(T));
}

// Reads a T from 's' at 'offset'.
template <typename T>
T Load(const std::string& s, size_t offset) {
  T v;
  std::memcpy(&v, s.data() + offset, sizeof(T));
  return v;
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_TEMP_DIR_H_
