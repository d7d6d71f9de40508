#include "core/data/run_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/common/atomic_file.h"
#include "core/common/crc32c.h"
#include "core/data/container_file.h"
#include "core/data/exploration.h"
#include "core/data/recorded_run.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/temp_dir.h"

namespace mirage::data {
namespace {

using ::mirage::testing::ListDir;
using ::mirage::testing::ScopedTestDir;
using ::mirage::testing::Store;

using ::testing::HasSubstr;

// A small hand-made run with distinct values in every field.
RecordedRun SmallRun() {
  RecordedRun run;
  run.dataset = "d1.0";
  run.seed = 0x0123456789ABCDEFULL;
  run.rate_hz = 50.0;
  run.provenance = "unit test \xe2\x9c\x93";
  for (int i = 0; i < 3; ++i) {
    const double k = i;
    run.records.push_back(
        {0.02 * k, {1.0 + k, -2.0 - k, 0.1 * k}, {0.3 + k, -0.4}, {0.5, 0.6 * k}});
  }
  return run;
}

RecordedRun ExploredRun(double seconds) {
  ExplorationConfig config = ExplorationPresetD10();
  config.duration_s = seconds;
  absl::StatusOr<RecordedRun> run = Explore(config, 77);
  EXPECT_TRUE(run.ok()) << run.status();
  return *run;
}

void ExpectSameRun(const RecordedRun& a, const RecordedRun& b) {
  EXPECT_EQ(a.dataset, b.dataset);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.rate_hz, b.rate_hz);
  EXPECT_EQ(a.provenance, b.provenance);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (size_t i = 0; i < a.records.size(); ++i) {
    const RunRecord& x = a.records[i];
    const RunRecord& y = b.records[i];
    ASSERT_EQ(x.t, y.t) << i;
    ASSERT_EQ(x.pose.x, y.pose.x) << i;
    ASSERT_EQ(x.pose.y, y.pose.y) << i;
    ASSERT_EQ(x.pose.yaw, y.pose.yaw) << i;
    ASSERT_EQ(x.velocity.v, y.velocity.v) << i;
    ASSERT_EQ(x.velocity.w, y.velocity.w) << i;
    ASSERT_EQ(x.command.v, y.command.v) << i;
    ASSERT_EQ(x.command.w, y.command.w) << i;
  }
}

// Offset of the record count in a run payload.
size_t CountOffset(const RecordedRun& run) {
  return 4 + 4 + run.dataset.size() + 8 + 8 + 4 + run.provenance.size();
}

absl::Status DecodeStatus(const std::string& payload) {
  return DecodeRunPayload("run.mrg", payload).status();
}

// Wraps a payload in a valid container on disk and reads it back as a run file.
absl::Status ReadPayloadAsFile(const std::string& path, const std::string& payload) {
  EXPECT_TRUE(
      common::WriteFileAtomically(path, EncodeContainer(FileKind::kRecordedRun, payload)).ok());
  return ReadRunFile(path).status();
}

TEST(RunFileTest, RoundTripFieldByField) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  RecordedRun no_records;
  no_records.rate_hz = 10.0;
  for (const RecordedRun& run : {SmallRun(), ExploredRun(20.0), no_records}) {
    const std::string path = dir + "/run.mrg";
    ASSERT_TRUE(WriteRunFile(path, run).ok());
    absl::StatusOr<RecordedRun> back = ReadRunFile(path);
    ASSERT_TRUE(back.ok()) << back.status();
    ExpectSameRun(run, *back);
  }
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("run.mrg"));
}

TEST(RunFileTest, FileIsExactlyHeaderPlusPayload) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const RecordedRun run = SmallRun();
  const std::string path = dir + "/run.mrg";
  ASSERT_TRUE(WriteRunFile(path, run).ok());
  absl::StatusOr<std::string> raw = common::ReadFile(path);
  ASSERT_TRUE(raw.ok());
  const std::string payload = EncodeRunPayload(run);
  EXPECT_EQ(payload.size(), CountOffset(run) + 8 + 64 * run.records.size());
  EXPECT_EQ(raw->size(), kContainerHeaderSize + payload.size());
  EXPECT_EQ(*raw, EncodeContainer(FileKind::kRecordedRun, payload));
}

TEST(RunFileTest, EveryTruncationIsRefusedNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/run.mrg";
  ASSERT_TRUE(WriteRunFile(path, SmallRun()).ok());
  const std::string file = *common::ReadFile(path);
  const std::string cut = dir + "/cut.mrg";
  for (size_t len = 0; len < file.size(); ++len) {
    ASSERT_TRUE(common::WriteFileAtomically(cut, file.substr(0, len)).ok());
    absl::StatusOr<RecordedRun> r = ReadRunFile(cut);
    ASSERT_FALSE(r.ok()) << "length " << len;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(cut)) << "length " << len;
  }
}

TEST(RunFileTest, TruncationsOfALargeFileAreRefused) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/big.mrg";
  ASSERT_TRUE(WriteRunFile(path, ExploredRun(30.0)).ok());
  const std::string file = *common::ReadFile(path);
  ASSERT_GT(file.size(), 90000u);
  const std::string cut = dir + "/cut.mrg";
  for (size_t len = 0; len < file.size(); len += (len < 300 || len + 300 > file.size()) ? 1 : 397) {
    ASSERT_TRUE(common::WriteFileAtomically(cut, file.substr(0, len)).ok());
    absl::StatusOr<RecordedRun> r = ReadRunFile(cut);
    ASSERT_FALSE(r.ok()) << "length " << len;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(cut)) << "length " << len;
  }
}

TEST(RunFileTest, EveryByteFlipIsRefusedNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/run.mrg";
  ASSERT_TRUE(WriteRunFile(path, SmallRun()).ok());
  const std::string file = *common::ReadFile(path);
  const std::string bad_path = dir + "/bad.mrg";
  for (size_t i = 0; i < file.size(); ++i) {
    for (int mask : {0x01, 0xFF}) {
      std::string bad = file;
      bad[i] = static_cast<char>(bad[i] ^ mask);
      ASSERT_TRUE(common::WriteFileAtomically(bad_path, bad).ok());
      absl::StatusOr<RecordedRun> r = ReadRunFile(bad_path);
      ASSERT_FALSE(r.ok()) << "byte " << i << " mask " << mask;
      EXPECT_THAT(std::string(r.status().message()), HasSubstr(bad_path)) << "byte " << i;
    }
  }
}

TEST(RunFileTest, ForeignFilesAreRefused) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/foreign.bin";
  const std::vector<std::string> foreign = {
      std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x08\x06\0\0\0\x1f\xf3\xff",
                  32),
      "#!/bin/sh\necho this is a shell script, not a recorded run\n",
      std::string("\x13\x37\xc0\xde\x00\x01\x02\x03\xfe\xed\xfa\xce\x99\x42\x17\x00", 16)};
  for (const std::string& bytes : foreign) {
    ASSERT_TRUE(common::WriteFileAtomically(path, bytes).ok());
    absl::StatusOr<RecordedRun> r = ReadRunFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
    EXPECT_THAT(std::string(r.status().message()), HasSubstr("not a Mirage data file"));
  }
  // An empty file is refused too (as truncated: it could be a cut-off run file).
  ASSERT_TRUE(common::WriteFileAtomically(path, "").ok());
  absl::StatusOr<RecordedRun> empty = ReadRunFile(path);
  ASSERT_FALSE(empty.ok());
  EXPECT_THAT(std::string(empty.status().message()), HasSubstr(path));
  // A missing file.
  absl::StatusOr<RecordedRun> missing = ReadRunFile(dir + "/missing.mrg");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr(dir + "/missing.mrg"));
}

TEST(RunFileTest, SampleFileReadAsRunNamesBothKinds) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/samples.mrg";
  ASSERT_TRUE(
      WriteContainerFile(path, FileKind::kTrainingSamples, EncodeRunPayload(SmallRun())).ok());
  absl::StatusOr<RecordedRun> r = ReadRunFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("training samples"));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("recorded run"));
}

TEST(RunFileTest, NewerContainerVersionIsNotSupported) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/v2.mrg";
  std::string file = EncodeContainer(FileKind::kRecordedRun, EncodeRunPayload(SmallRun()));
  Store<uint32_t>(&file, 8, kContainerVersion + 1);
  Store<uint32_t>(&file, 28, common::Crc32c(file.data(), 28));
  ASSERT_TRUE(common::WriteFileAtomically(path, file).ok());
  absl::StatusOr<RecordedRun> r = ReadRunFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("not supported"));
}

TEST(RunFileTest, OverwriteIsAtomicAndFailedWriteLeavesNothing) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/run.mrg";
  ASSERT_TRUE(WriteRunFile(path, ExploredRun(5.0)).ok());
  const RecordedRun second = SmallRun();
  ASSERT_TRUE(WriteRunFile(path, second).ok());
  absl::StatusOr<RecordedRun> back = ReadRunFile(path);
  ASSERT_TRUE(back.ok());
  ExpectSameRun(second, *back);
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("run.mrg"));
  const absl::Status s = WriteRunFile(dir + "/missing/run.mrg", second);
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(std::string(s.message()), HasSubstr(dir + "/missing/run.mrg"));
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("run.mrg"));
}

TEST(RunFileTest, UnreadableRunsAreNotWritten) {
  const ScopedTestDir scoped;
  const std::string path = scoped.path() + "/run.mrg";
  ASSERT_TRUE(WriteRunFile(path, SmallRun()).ok());
  RecordedRun bad = SmallRun();
  bad.records[1].pose.x = NAN;
  absl::Status s = WriteRunFile(path, bad);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("non-finite"));
  bad = SmallRun();
  bad.records[2].t = bad.records[1].t;
  EXPECT_EQ(WriteRunFile(path, bad).code(), absl::StatusCode::kInvalidArgument);
  // The old file is still there and intact.
  absl::StatusOr<RecordedRun> back = ReadRunFile(path);
  ASSERT_TRUE(back.ok());
  ExpectSameRun(SmallRun(), *back);
}

TEST(RunPayloadTest, CountMustAgreeWithTheBytes) {
  const RecordedRun run = SmallRun();
  const std::string payload = EncodeRunPayload(run);
  const size_t at = CountOffset(run);
  for (uint64_t count : {uint64_t{0}, uint64_t{2}, uint64_t{4}, uint64_t{1} << 58, UINT64_MAX}) {
    std::string bad = payload;
    Store<uint64_t>(&bad, at, count);
    const absl::Status s = DecodeStatus(bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << count << ": " << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr("run.mrg"));
    EXPECT_THAT(std::string(s.message()), HasSubstr("records"));
  }
  // Bytes that are not a whole record.
  EXPECT_EQ(DecodeStatus(payload + "xyz").code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeStatus(payload.substr(0, payload.size() - 1)).code(),
            absl::StatusCode::kDataLoss);
  // Every truncation of the payload.
  for (size_t len = 0; len < payload.size(); ++len) {
    const absl::Status s = DecodeStatus(payload.substr(0, len));
    ASSERT_EQ(s.code(), absl::StatusCode::kDataLoss) << len << ": " << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr("run.mrg"));
  }
  // A string length running past the end.
  std::string long_name = payload;
  Store<uint32_t>(&long_name, 4, 0xFFFFFFFFu);
  EXPECT_EQ(DecodeStatus(long_name).code(), absl::StatusCode::kDataLoss);
}

TEST(RunPayloadTest, NonFiniteValuesAreRefused) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  for (int field = 0; field < 8; ++field) {
    for (double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
      RecordedRun run = SmallRun();
      RunRecord& r = run.records[1];
      double* fields[8] = {&r.t,          &r.pose.x,     &r.pose.y,    &r.pose.yaw,
                           &r.velocity.v, &r.velocity.w, &r.command.v, &r.command.w};
      *fields[field] = bad;
      const std::string payload = EncodeRunPayload(run);
      const absl::Status s = DecodeStatus(payload);
      EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << "field " << field;
      EXPECT_THAT(std::string(s.message()), HasSubstr("record 1"));
      EXPECT_THAT(std::string(s.message()), HasSubstr("non-finite"));
      // The same through a file with a valid container: the payload check names the path.
      const std::string path = dir + "/nonfinite.mrg";
      const absl::Status f = ReadPayloadAsFile(path, payload);
      EXPECT_EQ(f.code(), absl::StatusCode::kDataLoss);
      EXPECT_THAT(std::string(f.message()), HasSubstr(path));
    }
  }
}

TEST(RunPayloadTest, TimesMustIncrease) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  for (double t2 : {0.02, 0.01, -1.0}) {  // equal to record 1, then decreasing
    RecordedRun run = SmallRun();
    run.records[2].t = t2;
    const std::string payload = EncodeRunPayload(run);
    const absl::Status s = DecodeStatus(payload);
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << t2;
    EXPECT_THAT(std::string(s.message()), HasSubstr("record 2"));
    EXPECT_THAT(std::string(s.message()), HasSubstr("does not increase"));
    const std::string path = dir + "/time.mrg";
    const absl::Status f = ReadPayloadAsFile(path, payload);
    EXPECT_THAT(std::string(f.message()), HasSubstr(path));
    EXPECT_THAT(std::string(f.message()), HasSubstr("does not increase"));
  }
  // A negative first time is fine as long as the times increase.
  RecordedRun run = SmallRun();
  run.records[0].t = -5.0;
  EXPECT_TRUE(DecodeStatus(EncodeRunPayload(run)).ok());
}

TEST(RunPayloadTest, RateAndVersionAreChecked) {
  for (double rate : {0.0, -50.0, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity()}) {
    RecordedRun run = SmallRun();
    run.rate_hz = rate;
    const absl::Status s = DecodeStatus(EncodeRunPayload(run));
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << rate;
    EXPECT_THAT(std::string(s.message()), HasSubstr("rate"));
  }
  std::string payload = EncodeRunPayload(SmallRun());
  Store<uint32_t>(&payload, 0, 2);
  const absl::Status s = DecodeStatus(payload);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("run.mrg"));
  EXPECT_THAT(std::string(s.message()), HasSubstr("not supported"));
}

}  // namespace
}  // namespace mirage::data
