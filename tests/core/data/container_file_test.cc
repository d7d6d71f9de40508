#include "core/data/container_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/common/atomic_file.h"
#include "core/common/crc32c.h"
#include "core/common/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/temp_dir.h"

namespace mirage::data {
namespace {

using ::mirage::testing::ListDir;
using ::mirage::testing::Load;
using ::mirage::testing::ScopedTestDir;
using ::mirage::testing::Store;

using ::testing::HasSubstr;

constexpr char kName[] = "/some/dir/file.mrg";

// Patches a header field and recomputes the header checksum, so only the field is wrong.
template <typename T>
std::string PatchHeader(std::string file, size_t offset, T value) {
  Store(&file, offset, value);
  Store<uint32_t>(&file, 28, common::Crc32c(file.data(), 28));
  return file;
}

std::string RandomPayload(uint64_t seed, size_t n) {
  common::Rng rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng.UniformInt(0, 255));
  return s;
}

absl::Status Decode(const std::string& bytes, FileKind kind = FileKind::kRecordedRun) {
  return DecodeContainer(kName, bytes, kind).status();
}

TEST(ContainerFileTest, KindNames) {
  EXPECT_EQ(FileKindName(FileKind::kRecordedRun), "recorded run");
  EXPECT_EQ(FileKindName(FileKind::kTrainingSamples), "training samples");
}

TEST(ContainerFileTest, HeaderLayout) {
  const std::string payload = "payload bytes";
  const std::string file = EncodeContainer(FileKind::kTrainingSamples, payload);
  ASSERT_EQ(file.size(), kContainerHeaderSize + payload.size());
  EXPECT_EQ(file.substr(0, 8), std::string("MIRAGE\x1a\n"));
  EXPECT_EQ(Load<uint32_t>(file, 8), kContainerVersion);
  EXPECT_EQ(Load<uint32_t>(file, 12), 2u);
  EXPECT_EQ(Load<uint64_t>(file, 16), payload.size());
  EXPECT_EQ(Load<uint32_t>(file, 24), common::Crc32c(payload.data(), payload.size()));
  EXPECT_EQ(Load<uint32_t>(file, 28), common::Crc32c(file.data(), 28));
  EXPECT_EQ(file.substr(kContainerHeaderSize), payload);
}

TEST(ContainerFileTest, EncodeDecodeRoundTrip) {
  for (size_t n : {0, 1, 7, 100, 5000}) {
    for (FileKind kind : {FileKind::kRecordedRun, FileKind::kTrainingSamples}) {
      const std::string payload = RandomPayload(n, n);
      const std::string file = EncodeContainer(kind, payload);
      absl::StatusOr<absl::string_view> got = DecodeContainer(kName, file, kind);
      ASSERT_TRUE(got.ok()) << got.status();
      EXPECT_EQ(std::string(*got), payload);
    }
  }
}

TEST(ContainerFileTest, FileRoundTripIsExactlyHeaderPlusPayload) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/a.mrg";
  const std::string payload = RandomPayload(1, 333);
  ASSERT_TRUE(WriteContainerFile(path, FileKind::kRecordedRun, payload).ok());
  absl::StatusOr<std::string> raw = common::ReadFile(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(*raw, EncodeContainer(FileKind::kRecordedRun, payload));
  std::string back;
  ASSERT_TRUE(ReadContainerFile(path, FileKind::kRecordedRun, &back).ok());
  EXPECT_EQ(back, payload);
  // Overwrite with another payload: replaced, and no temporary files left.
  ASSERT_TRUE(WriteContainerFile(path, FileKind::kRecordedRun, "second").ok());
  ASSERT_TRUE(ReadContainerFile(path, FileKind::kRecordedRun, &back).ok());
  EXPECT_EQ(back, "second");
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("a.mrg"));
}

TEST(ContainerFileTest, EveryTruncationIsRefusedNamingTheFile) {
  const std::string file = EncodeContainer(FileKind::kRecordedRun, RandomPayload(2, 64));
  for (size_t len = 0; len < file.size(); ++len) {
    const absl::Status s = Decode(file.substr(0, len));
    ASSERT_FALSE(s.ok()) << "length " << len;
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << "length " << len << ": " << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr(kName)) << "length " << len;
    EXPECT_THAT(std::string(s.message()), HasSubstr("truncated")) << "length " << len << ": " << s;
  }
}

TEST(ContainerFileTest, TruncatedFileOnDiskNamesThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/cut.mrg";
  const std::string file = EncodeContainer(FileKind::kRecordedRun, RandomPayload(3, 40));
  for (size_t len : {size_t{0}, size_t{5}, size_t{8}, size_t{31}, size_t{32}, file.size() - 1}) {
    ASSERT_TRUE(common::WriteFileAtomically(path, file.substr(0, len)).ok());
    std::string payload;
    const absl::Status s = ReadContainerFile(path, FileKind::kRecordedRun, &payload);
    ASSERT_FALSE(s.ok()) << len;
    EXPECT_THAT(std::string(s.message()), HasSubstr(path)) << len;
  }
}

TEST(ContainerFileTest, EveryByteFlipAndBitFlipIsRefused) {
  const std::string file = EncodeContainer(FileKind::kTrainingSamples, RandomPayload(4, 48));
  for (size_t i = 0; i < file.size(); ++i) {
    for (int mask : {0x01, 0x80, 0xFF, 0x5A}) {
      std::string bad = file;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      const absl::Status s = Decode(bad, FileKind::kTrainingSamples);
      ASSERT_FALSE(s.ok()) << "byte " << i << " mask " << mask;
      EXPECT_THAT(std::string(s.message()), HasSubstr(kName));
      if (i < 8) {
        EXPECT_THAT(std::string(s.message()), HasSubstr("not a Mirage data file"));
      } else if (i < kContainerHeaderSize) {  // the header checksum covers bytes 0..27
        EXPECT_THAT(std::string(s.message()), HasSubstr("corrupt header")) << i;
      } else {
        EXPECT_THAT(std::string(s.message()), HasSubstr("corrupt payload")) << i;
      }
    }
  }
}

TEST(ContainerFileTest, ForeignFilesAreNotMirageDataFiles) {
  std::vector<std::string> foreign = {
      std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\x06\0\0\0", 29),
      "plain text, long enough to hold a header and then some more bytes",
      "abc",
      "MIRAGF\x1a\n and the rest of a header.............",
      std::string(64, '\0'),
  };
  for (int i = 0; i < 20; ++i) {
    foreign.push_back(RandomPayload(100 + static_cast<uint64_t>(i), 10 + 7 * i));
  }
  for (const std::string& bytes : foreign) {
    const absl::Status s = Decode(bytes);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr(kName));
    EXPECT_THAT(std::string(s.message()), HasSubstr("not a Mirage data file"));
  }
}

// An empty file, or a prefix of the magic, could be a cut-off Mirage file: it is refused as
// truncated (not as foreign).
TEST(ContainerFileTest, EmptyFileAndMagicPrefixAreTruncated) {
  for (const std::string bytes : {"", "M", "MIRAG", "MIRAGE\x1a"}) {
    const absl::Status s = Decode(bytes);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr(kName));
    EXPECT_THAT(std::string(s.message()), HasSubstr("truncated"));
  }
}

TEST(ContainerFileTest, WrongKindNamesBothKinds) {
  const std::string run = EncodeContainer(FileKind::kRecordedRun, "x");
  const absl::Status s = Decode(run, FileKind::kTrainingSamples);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr(kName));
  EXPECT_THAT(std::string(s.message()), HasSubstr("recorded run"));
  EXPECT_THAT(std::string(s.message()), HasSubstr("training samples"));
  // A kind this build does not know.
  const absl::Status unknown = Decode(PatchHeader<uint32_t>(run, 12, 7), FileKind::kRecordedRun);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(unknown.message()), HasSubstr(kName));
}

TEST(ContainerFileTest, OtherVersionsAreNotSupported) {
  const std::string file = EncodeContainer(FileKind::kRecordedRun, "payload");
  for (uint32_t version : {kContainerVersion + 1, 0u, 1000u}) {
    const absl::Status s = Decode(PatchHeader(file, 8, version));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(s.message()), HasSubstr(kName));
    EXPECT_THAT(std::string(s.message()), HasSubstr("not supported"));
    EXPECT_THAT(std::string(s.message()), HasSubstr(std::to_string(version)));
  }
}

TEST(ContainerFileTest, SizeFieldMustMatchTheFile) {
  const std::string file = EncodeContainer(FileKind::kRecordedRun, "0123456789");
  const absl::Status longer = Decode(PatchHeader<uint64_t>(file, 16, 11));
  EXPECT_EQ(longer.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(longer.message()), HasSubstr("truncated"));
  const absl::Status shorter = Decode(PatchHeader<uint64_t>(file, 16, 9));
  EXPECT_EQ(shorter.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(shorter.message()), HasSubstr("trailing bytes"));
  const absl::Status huge = Decode(PatchHeader<uint64_t>(file, 16, UINT64_MAX));
  EXPECT_EQ(huge.code(), absl::StatusCode::kDataLoss);
  // Bytes appended to a valid file.
  const absl::Status trailing = Decode(file + "junk");
  EXPECT_EQ(trailing.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(trailing.message()), HasSubstr("trailing bytes"));
  EXPECT_THAT(std::string(trailing.message()), HasSubstr(kName));
}

TEST(ContainerFileTest, ReadErrorsNameThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  std::string payload;
  const absl::Status missing =
      ReadContainerFile(dir + "/nope.mrg", FileKind::kRecordedRun, &payload);
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.message()), HasSubstr(dir + "/nope.mrg"));
  const absl::Status write = WriteContainerFile(dir + "/no/dir.mrg", FileKind::kRecordedRun, "x");
  EXPECT_FALSE(write.ok());
  EXPECT_THAT(std::string(write.message()), HasSubstr(dir + "/no/dir.mrg"));
  EXPECT_TRUE(ListDir(dir).empty());
}

}  // namespace
}  // namespace mirage::data
