#ifndef MIRAGE_CORE_COMMON_BYTE_IO_H_
#define MIRAGE_CORE_COMMON_BYTE_IO_H_

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include "absl/strings/string_view.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace mirage::common {

// Appends fixed-width little-endian values to a byte string (the file formats' encoding).
class ByteWriter {
 public:
  template <typename T>
  void Put(T value) {
    static_assert(std::is_arithmetic_v<T>, "arithmetic types only");
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  template <typename T>
  void PutArray(const T* values, size_t count) {
    static_assert(std::is_arithmetic_v<T>, "arithmetic types only");
    out_.append(reinterpret_cast<const char*>(values), count * sizeof(T));
  }
  // A u32 length followed by the bytes.
  void PutString(absl::string_view s) {
    Put<uint32_t>(static_cast<uint32_t>(s.size()));
    out_.append(s.data(), s.size());
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

// Reads what ByteWriter wrote, never past the end: every read that would overrun returns
// DataLoss naming 'what' was being read.
class ByteReader {
 public:
  explicit ByteReader(absl::string_view data) : data_(data) {}

  template <typename T>
  absl::Status Get(T* value, absl::string_view what) {
    if (remaining() < sizeof(T)) return Overrun(what, sizeof(T));
    std::memcpy(value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return absl::OkStatus();
  }
  template <typename T>
  absl::Status GetArray(T* values, size_t count, absl::string_view what) {
    if (count > remaining() / sizeof(T)) return Overrun(what, count * sizeof(T));
    if (count == 0) return absl::OkStatus();  // 'values' may be null then (an empty vector)
    std::memcpy(values, data_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
    return absl::OkStatus();
  }
  absl::Status GetString(std::string* s, absl::string_view what) {
    uint32_t size = 0;
    if (absl::Status st = Get(&size, what); !st.ok()) return st;
    if (size > remaining()) return Overrun(what, size);
    s->assign(data_.data() + pos_, size);
    pos_ += size;
    return absl::OkStatus();
  }
  size_t remaining() const { return data_.size() - pos_; }

 private:
  absl::Status Overrun(absl::string_view what, size_t need) const {
    return absl::DataLossError(absl::StrCat("payload ends inside ", what, " (needs ", need,
                                            " bytes at offset ", pos_, ", ", remaining(),
                                            " left)"));
  }

  absl::string_view data_;
  size_t pos_ = 0;
};

}  // namespace mirage::common

#endif  // MIRAGE_CORE_COMMON_BYTE_IO_H_
