#include "core/common/crc32c.h"

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/rng.h"
#include "gtest/gtest.h"

namespace mirage::common {
namespace {

// Bitwise reference CRC-32C (reflected polynomial 0x82F63B78), no tables or intrinsics.
uint32_t ReferenceCrc32c(const std::string& s) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : s) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
  }
  return ~crc;
}

uint32_t Crc(const std::string& s) { return Crc32c(s.data(), s.size()); }

std::string RandomBytes(Rng& rng, size_t n) {
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng.UniformInt(0, 255));
  return s;
}

TEST(Crc32cTest, KnownVectors) {
  EXPECT_EQ(Crc("123456789"), 0xE3069283u);
  EXPECT_EQ(Crc(std::string(32, '\0')), 0x8A9136AAu);
  EXPECT_EQ(Crc(std::string(32, '\xff')), 0x62A8AB43u);  // RFC 3720 B.4
  std::string ascending(32, '\0');
  for (int i = 0; i < 32; ++i) ascending[static_cast<size_t>(i)] = static_cast<char>(i);
  EXPECT_EQ(Crc(ascending), 0x46DD794Eu);  // RFC 3720 B.4
  std::string descending(32, '\0');
  for (int i = 0; i < 32; ++i) descending[static_cast<size_t>(i)] = static_cast<char>(31 - i);
  EXPECT_EQ(Crc(descending), 0x113FDB5Cu);  // RFC 3720 B.4
}

TEST(Crc32cTest, EmptyInputIsZeroAndKeepsTheRunningValue) {
  EXPECT_EQ(Crc32c(nullptr, 0), 0u);
  EXPECT_EQ(Crc32c("", 0, 0xE3069283u), 0xE3069283u);
}

TEST(Crc32cTest, MatchesBitwiseReferenceForEveryLengthAndAlignment) {
  Rng rng(1);
  const std::string data = RandomBytes(rng, 300);
  for (size_t offset = 0; offset < 9; ++offset) {
    for (size_t len = 0; len + offset <= data.size(); len += (len < 40 ? 1 : 13)) {
      const std::string piece = data.substr(offset, len);
      ASSERT_EQ(Crc32c(data.data() + offset, len), ReferenceCrc32c(piece))
          << "offset " << offset << " length " << len;
    }
  }
}

TEST(Crc32cTest, IncrementalEqualsOneShot) {
  Rng rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = static_cast<size_t>(rng.UniformInt(0, 500));
    const std::string data = RandomBytes(rng, n);
    const uint32_t one_shot = Crc(data);
    // Split into up to four random pieces.
    uint32_t crc = 0;
    size_t pos = 0;
    for (int piece = 0; piece < 3; ++piece) {
      const size_t len = static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(n - pos)));
      crc = Crc32c(data.data() + pos, len, crc);
      pos += len;
    }
    crc = Crc32c(data.data() + pos, n - pos, crc);
    ASSERT_EQ(crc, one_shot) << "trial " << trial;
  }
  // Byte at a time.
  const std::string s = "123456789";
  uint32_t crc = 0;
  for (char c : s) crc = Crc32c(&c, 1, crc);
  EXPECT_EQ(crc, 0xE3069283u);
}

TEST(Crc32cTest, EverySingleBitFlipChangesTheChecksum) {
  Rng rng(3);
  std::string data = RandomBytes(rng, 64);
  const uint32_t original = Crc(data);
  for (size_t i = 0; i < data.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      data[i] = static_cast<char>(data[i] ^ (1 << bit));
      EXPECT_NE(Crc(data), original) << "byte " << i << " bit " << bit;
      data[i] = static_cast<char>(data[i] ^ (1 << bit));
    }
  }
  EXPECT_EQ(Crc(data), original);
}

TEST(Crc32cTest, DependsOnOrderAndLength) {
  EXPECT_NE(Crc("ab"), Crc("ba"));
  EXPECT_NE(Crc(std::string(1, '\0')), Crc(std::string(2, '\0')));
  EXPECT_NE(Crc(std::string(32, '\0')), Crc(std::string(33, '\0')));
}

}  // namespace
}  // namespace mirage::common
