#include "core/data/sample_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "core/common/atomic_file.h"
#include "core/common/crc32c.h"
#include "core/common/rng.h"
#include "core/data/container_file.h"
#include "core/data/run_file.h"
#include "core/data/sample_set.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/temp_dir.h"

namespace mirage::data {
namespace {

using ::mirage::testing::ListDir;
using ::mirage::testing::ScopedTestDir;
using ::mirage::testing::Store;

using ::testing::HasSubstr;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

geometry::LidarSpec SmallLidar() {
  geometry::LidarSpec l;
  l.beams = 6;
  l.angle_min = -1.0;
  l.angle_increment = 0.4;
  l.range_min = 0.1;
  l.range_max = 3.0;
  l.mount = {0.05, -0.01, 0.02};
  return l;
}

SampleSet MakeSet(const geometry::LidarSpec& lidar, size_t n, uint64_t seed,
                  Technique technique = Technique::kMinimal) {
  common::Rng rng(seed);
  SampleSet set;
  set.technique = technique;
  set.provenance = "test set seed " + std::to_string(seed);
  set.lidar = lidar;
  const auto uniform = [&](double lo, double hi) {
    return static_cast<float>(rng.Uniform(lo, hi));
  };
  for (size_t i = 0; i < n * static_cast<size_t>(lidar.beams); ++i) {
    set.ranges.push_back(uniform(0.0, lidar.range_max));
  }
  for (size_t i = 0; i < n; ++i) {
    const double a = rng.Uniform(-M_PI, M_PI);
    set.goal.insert(set.goal.end(),
                    {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))});
    set.velocity.insert(set.velocity.end(), {uniform(0.0, 1.0), uniform(-1.5, 1.5)});
    set.action.insert(set.action.end(), {uniform(0.0, 1.0), uniform(-1.5, 1.5)});
    set.source.push_back(static_cast<uint32_t>(rng.UniformInt(0, 1 << 30)));
    set.flipped.push_back(static_cast<uint8_t>(i % 2));
  }
  if (n > 0) set.ranges[0] = static_cast<float>(lidar.range_max);  // the bound is allowed
  return set;
}

void ExpectSameSet(const SampleSet& a, const SampleSet& b) {
  EXPECT_EQ(a.technique, b.technique);
  EXPECT_EQ(a.provenance, b.provenance);
  EXPECT_EQ(a.lidar.beams, b.lidar.beams);
  EXPECT_EQ(a.lidar.angle_min, b.lidar.angle_min);
  EXPECT_EQ(a.lidar.angle_increment, b.lidar.angle_increment);
  EXPECT_EQ(a.lidar.range_min, b.lidar.range_min);
  EXPECT_EQ(a.lidar.range_max, b.lidar.range_max);
  EXPECT_EQ(a.lidar.mount.x, b.lidar.mount.x);
  EXPECT_EQ(a.lidar.mount.y, b.lidar.mount.y);
  EXPECT_EQ(a.lidar.mount.yaw, b.lidar.mount.yaw);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.flipped, b.flipped);
}

// Payload offset of the sample count.
size_t CountOffset(const SampleSet& set) { return 4 + 4 + 4 + set.provenance.size() + 4 + 56; }

absl::Status DecodeStatus(const std::string& payload) {
  return DecodeSamplePayload("s.mrg", payload).status();
}

absl::Status ReadPayloadAsFile(const std::string& path, const std::string& payload) {
  EXPECT_TRUE(
      common::WriteFileAtomically(path, EncodeContainer(FileKind::kTrainingSamples, payload)).ok());
  return ReadSampleFile(path).status();
}

TEST(SampleFileTest, TechniqueNames) {
  EXPECT_STREQ(TechniqueName(Technique::kMostConstrained), "most-constrained");
  EXPECT_STREQ(TechniqueName(Technique::kMinimal), "minimal");
}

TEST(SampleFileTest, RoundTripFieldByField) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/s.mrg";
  for (const SampleSet& set :
       {MakeSet(SmallLidar(), 5, 1, Technique::kMostConstrained), MakeSet(SmallLidar(), 0, 2),
        MakeSet(geometry::LidarSpec::Ust10lx(), 40, 3)}) {
    ASSERT_TRUE(ValidateSampleSet(set).ok()) << ValidateSampleSet(set);
    ASSERT_TRUE(WriteSampleFile(path, set).ok());
    absl::StatusOr<SampleSet> back = ReadSampleFile(path);
    ASSERT_TRUE(back.ok()) << back.status();
    ExpectSameSet(set, *back);
  }
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("s.mrg"));
}

TEST(SampleFileTest, FileIsExactlyHeaderPlusPayload) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/s.mrg";
  const SampleSet set = MakeSet(SmallLidar(), 3, 4);
  ASSERT_TRUE(WriteSampleFile(path, set).ok());
  const std::string payload = EncodeSamplePayload(set);
  EXPECT_EQ(payload.size(), CountOffset(set) + 8 + 3 * (6 * 4 + 6 * 4 + 4 + 1));
  absl::StatusOr<std::string> raw = common::ReadFile(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw->size(), kContainerHeaderSize + payload.size());
  EXPECT_EQ(*raw, EncodeContainer(FileKind::kTrainingSamples, payload));
}

TEST(SampleFileTest, TruncationsAreRefusedNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string cut = dir + "/cut.mrg";
  for (const SampleSet& set :
       {MakeSet(SmallLidar(), 3, 5), MakeSet(geometry::LidarSpec::Ust10lx(), 30, 6)}) {
    const std::string file = EncodeContainer(FileKind::kTrainingSamples, EncodeSamplePayload(set));
    const bool small = file.size() < 1000;
    for (size_t len = 0; len < file.size();
         len += (small || len < 300 || len + 300 > file.size()) ? 1 : 211) {
      ASSERT_TRUE(common::WriteFileAtomically(cut, file.substr(0, len)).ok());
      absl::StatusOr<SampleSet> r = ReadSampleFile(cut);
      ASSERT_FALSE(r.ok()) << "length " << len;
      EXPECT_THAT(std::string(r.status().message()), HasSubstr(cut)) << "length " << len;
    }
  }
}

TEST(SampleFileTest, EveryByteFlipIsRefusedNamingThePath) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/bad.mrg";
  const std::string file =
      EncodeContainer(FileKind::kTrainingSamples, EncodeSamplePayload(MakeSet(SmallLidar(), 2, 7)));
  for (size_t i = 0; i < file.size(); ++i) {
    std::string bad = file;
    bad[i] = static_cast<char>(bad[i] ^ (i % 2 == 0 ? 0x01 : 0xFF));
    ASSERT_TRUE(common::WriteFileAtomically(path, bad).ok());
    absl::StatusOr<SampleSet> r = ReadSampleFile(path);
    ASSERT_FALSE(r.ok()) << "byte " << i;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(path)) << "byte " << i;
  }
}

TEST(SampleFileTest, ForeignFilesAndWrongKindsAreRefused) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/x.mrg";
  for (const std::string& bytes :
       {std::string(
            "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90\x77\x53\xde", 33),
        std::string("GIF89a and then lots of image data that is not ours")}) {
    ASSERT_TRUE(common::WriteFileAtomically(path, bytes).ok());
    absl::StatusOr<SampleSet> r = ReadSampleFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
    EXPECT_THAT(std::string(r.status().message()), HasSubstr("not a Mirage data file"));
  }
  // A recorded run read as samples.
  RecordedRun run;
  run.rate_hz = 50.0;
  run.records.push_back({0.0, {}, {}, {}});
  ASSERT_TRUE(WriteRunFile(path, run).ok());
  absl::StatusOr<SampleSet> r = ReadSampleFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("recorded run"));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("training samples"));
  // A newer container version.
  std::string file =
      EncodeContainer(FileKind::kTrainingSamples, EncodeSamplePayload(MakeSet(SmallLidar(), 1, 8)));
  Store<uint32_t>(&file, 8, kContainerVersion + 1);
  Store<uint32_t>(&file, 28, common::Crc32c(file.data(), 28));
  ASSERT_TRUE(common::WriteFileAtomically(path, file).ok());
  r = ReadSampleFile(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(std::string(r.status().message()), HasSubstr(path));
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("not supported"));
}

TEST(SampleFileTest, InconsistentSetIsNotWrittenAndTheOldFileSurvives) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/s.mrg";
  ASSERT_TRUE(WriteSampleFile(path, MakeSet(SmallLidar(), 4, 9)).ok());
  const std::string before = *common::ReadFile(path);
  SampleSet bad = MakeSet(SmallLidar(), 4, 10);
  bad.goal.pop_back();
  const absl::Status s = WriteSampleFile(path, bad);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("not writing " + path));
  EXPECT_EQ(*common::ReadFile(path), before);
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("s.mrg"));
  // A valid overwrite replaces it, again without leftovers.
  const SampleSet next = MakeSet(SmallLidar(), 2, 11);
  ASSERT_TRUE(WriteSampleFile(path, next).ok());
  ExpectSameSet(next, *ReadSampleFile(path));
  EXPECT_THAT(ListDir(dir), ::testing::ElementsAre("s.mrg"));
}

using Mutation = std::pair<std::string, std::function<void(SampleSet&)>>;

// Each breaks one rule that both ValidateSampleSet and the decoder enforce.
std::vector<Mutation> ValueMutations() {
  return {
      {"NaN range", [](SampleSet& s) { s.ranges[3] = kNaN; }},
      {"inf goal", [](SampleSet& s) { s.goal[1] = kInf; }},
      {"NaN velocity", [](SampleSet& s) { s.velocity[2] = kNaN; }},
      {"-inf action", [](SampleSet& s) { s.action[0] = -kInf; }},
      {"negative range", [](SampleSet& s) { s.ranges[7] = -0.01f; }},
      {"range over max", [](SampleSet& s) { s.ranges[5] = 3.001f; }},
      {"flip flag 2", [](SampleSet& s) { s.flipped[1] = 2; }},
      {"unknown technique", [](SampleSet& s) { s.technique = static_cast<Technique>(3); }},
      {"zero beams", [](SampleSet& s) { s.lidar.beams = 0, s.ranges.clear(); }},
      {"NaN angle_min", [](SampleSet& s) { s.lidar.angle_min = std::nan(""); }},
      {"zero increment", [](SampleSet& s) { s.lidar.angle_increment = 0.0; }},
      {"over 2 pi", [](SampleSet& s) { s.lidar.angle_increment = 2.0; }},
      {"range_min >= max", [](SampleSet& s) { s.lidar.range_min = 3.0; }},
      {"NaN mount", [](SampleSet& s) { s.lidar.mount.yaw = std::nan(""); }},
  };
}

TEST(SampleSetValidateTest, RejectsEachInconsistency) {
  ASSERT_TRUE(ValidateSampleSet(MakeSet(SmallLidar(), 3, 12)).ok());
  std::vector<Mutation> cases = ValueMutations();
  cases.push_back({"short ranges", [](SampleSet& s) { s.ranges.pop_back(); }});
  cases.push_back({"long goal", [](SampleSet& s) { s.goal.push_back(0.0f); }});
  cases.push_back({"short velocity", [](SampleSet& s) { s.velocity.pop_back(); }});
  cases.push_back({"short action", [](SampleSet& s) { s.action.pop_back(); }});
  cases.push_back({"short flipped", [](SampleSet& s) { s.flipped.pop_back(); }});
  cases.push_back({"long source", [](SampleSet& s) { s.source.push_back(1); }});
  for (const auto& [what, mutate] : cases) {
    SampleSet set = MakeSet(SmallLidar(), 3, 12);
    mutate(set);
    const absl::Status s = ValidateSampleSet(set);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << what << ": " << s;
  }
}

TEST(SamplePayloadTest, DecoderRejectsBadValuesNamingTheFile) {
  const ScopedTestDir scoped;
  const std::string& dir = scoped.path();
  const std::string path = dir + "/bad.mrg";
  for (const auto& [what, mutate] : ValueMutations()) {
    SampleSet set = MakeSet(SmallLidar(), 3, 13);
    mutate(set);
    // The encoder does not validate, so this payload is well-formed but holds the bad value.
    const std::string payload = EncodeSamplePayload(set);
    const absl::Status s = DecodeStatus(payload);
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << what << ": " << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr("s.mrg")) << what;
    const absl::Status f = ReadPayloadAsFile(path, payload);
    EXPECT_EQ(f.code(), absl::StatusCode::kDataLoss) << what << ": " << f;
    EXPECT_THAT(std::string(f.message()), HasSubstr(path)) << what;
  }
}

TEST(SamplePayloadTest, CountsMustAgreeWithTheBytes) {
  const SampleSet set = MakeSet(SmallLidar(), 3, 14);
  const std::string payload = EncodeSamplePayload(set);
  ASSERT_TRUE(DecodeStatus(payload).ok());
  for (uint64_t count : {uint64_t{0}, uint64_t{2}, uint64_t{4}, uint64_t{1} << 60, UINT64_MAX}) {
    std::string bad = payload;
    Store<uint64_t>(&bad, CountOffset(set), count);
    const absl::Status s = DecodeStatus(bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss) << count;
    EXPECT_THAT(std::string(s.message()), HasSubstr("samples"));
  }
  // A beam count that disagrees with the ranges stored (still a valid layout).
  std::string beams = payload;
  Store<int32_t>(&beams, CountOffset(set) - 60, 5);
  EXPECT_EQ(DecodeStatus(beams).code(), absl::StatusCode::kDataLoss);
  // Extra or missing bytes, and arrays of the wrong length.
  EXPECT_EQ(DecodeStatus(payload + "x").code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeStatus(payload.substr(0, payload.size() - 1)).code(),
            absl::StatusCode::kDataLoss);
  SampleSet short_goal = set;
  short_goal.goal.pop_back();
  EXPECT_EQ(DecodeStatus(EncodeSamplePayload(short_goal)).code(), absl::StatusCode::kDataLoss);
  // Every truncation.
  for (size_t len = 0; len < payload.size(); ++len) {
    const absl::Status s = DecodeStatus(payload.substr(0, len));
    ASSERT_EQ(s.code(), absl::StatusCode::kDataLoss) << len << ": " << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr("s.mrg"));
  }
  // The payload version.
  std::string v2 = payload;
  Store<uint32_t>(&v2, 0, 2);
  const absl::Status s = DecodeStatus(v2);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("not supported"));
}

}  // namespace
}  // namespace mirage::data
