#include "core/geometry/lidar_spec.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace mirage::geometry {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void ExpectInvalid(const LidarSpec& spec, const std::string& what) {
  const absl::Status s = spec.Validate();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << what << ": " << s;
  EXPECT_FALSE(s.message().empty()) << what;
}

TEST(LidarSpecTest, DefaultAndUstAreValid) {
  EXPECT_TRUE(LidarSpec().Validate().ok());
  EXPECT_TRUE(LidarSpec::Ust10lx().Validate().ok());
  EXPECT_TRUE(LidarSpec::Ust10lx(30.0).Validate().ok());
}

TEST(LidarSpecTest, Ust10lxLayout) {
  const LidarSpec spec = LidarSpec::Ust10lx();
  EXPECT_EQ(spec.beams, 720);
  EXPECT_DOUBLE_EQ(spec.angle_min, -2.35619449);
  EXPECT_NEAR(spec.AngleMax(), 2.35619449, 1e-12);
  EXPECT_NEAR(spec.AngleMax() - spec.angle_min, 1.5 * M_PI, 1e-7);  // 270 degrees
  EXPECT_DOUBLE_EQ(spec.range_min, 0.0);
  EXPECT_DOUBLE_EQ(spec.range_max, 2.5);
  EXPECT_DOUBLE_EQ(LidarSpec::Ust10lx(10.0).range_max, 10.0);
  EXPECT_DOUBLE_EQ(spec.mount.x, 0.0);
  EXPECT_DOUBLE_EQ(spec.mount.y, 0.0);
  EXPECT_DOUBLE_EQ(spec.mount.yaw, 0.0);
  EXPECT_NEAR(spec.BeamAngle(1) - spec.BeamAngle(0), spec.angle_increment, 1e-15);
  // Beam i mirrors beam 719 - i.
  for (int i = 0; i < spec.beams; ++i) {
    EXPECT_NEAR(spec.BeamAngle(i), -spec.BeamAngle(spec.beams - 1 - i), 1e-12) << i;
  }
}

TEST(LidarSpecTest, MirrorSymmetry) {
  EXPECT_TRUE(LidarSpec::Ust10lx().IsMirrorSymmetric());
  LidarSpec forward = LidarSpec::Ust10lx();
  forward.mount.x = 0.2;  // along the axis: still symmetric
  EXPECT_TRUE(forward.IsMirrorSymmetric());
  LidarSpec left = LidarSpec::Ust10lx();
  left.mount.y = 0.05;
  EXPECT_FALSE(left.IsMirrorSymmetric());
  LidarSpec turned = LidarSpec::Ust10lx();
  turned.mount.yaw = 0.1;
  EXPECT_FALSE(turned.IsMirrorSymmetric());
  LidarSpec lopsided = LidarSpec::Ust10lx();
  lopsided.angle_min = -2.0;
  EXPECT_FALSE(lopsided.IsMirrorSymmetric());
  // Within the tolerance.
  LidarSpec nearly = LidarSpec::Ust10lx();
  nearly.mount.y = 1e-6;
  EXPECT_FALSE(nearly.IsMirrorSymmetric());
  EXPECT_TRUE(nearly.IsMirrorSymmetric(1e-5));
  // A symmetric layout with an odd number of beams (one straight ahead).
  LidarSpec odd;
  odd.beams = 5;
  odd.angle_min = -1.0;
  odd.angle_increment = 0.5;
  EXPECT_TRUE(odd.IsMirrorSymmetric());
  EXPECT_NEAR(odd.BeamAngle(2), 0.0, 1e-15);
}

TEST(LidarSpecTest, SensorPoseComposesTheMount) {
  LidarSpec spec;
  spec.mount = {0.1, 0.0, M_PI / 2};
  const Pose2 sensor = spec.SensorPose({1.0, 2.0, M_PI / 2});
  EXPECT_NEAR(sensor.x, 1.0, 1e-12);
  EXPECT_NEAR(sensor.y, 2.1, 1e-12);
  EXPECT_NEAR(sensor.yaw, M_PI, 1e-12);
}

TEST(LidarSpecTest, ValidateRejectsBadBeamCounts) {
  for (int beams : {0, -1, -720, 100001}) {
    LidarSpec spec;
    spec.beams = beams;
    spec.angle_increment = 1e-5;
    ExpectInvalid(spec, "beams " + std::to_string(beams));
    EXPECT_THAT(std::string(spec.Validate().message()), HasSubstr(std::to_string(beams)));
  }
  LidarSpec one;
  one.beams = 1;
  one.angle_increment = 0.01;  // a single beam's increment is its width
  EXPECT_TRUE(one.Validate().ok()) << one.Validate();
}

TEST(LidarSpecTest, ValidateRejectsBadAngles) {
  const std::vector<std::pair<std::string, std::function<void(LidarSpec&)>>> cases = {
      {"NaN angle_min", [](LidarSpec& s) { s.angle_min = kNaN; }},
      {"inf angle_min", [](LidarSpec& s) { s.angle_min = -kInf; }},
      {"NaN increment", [](LidarSpec& s) { s.angle_increment = kNaN; }},
      {"inf increment", [](LidarSpec& s) { s.angle_increment = kInf; }},
      {"zero increment", [](LidarSpec& s) { s.angle_increment = 0.0; }},
      {"negative increment", [](LidarSpec& s) { s.angle_increment = -0.01; }},
      {"over 2 pi", [](LidarSpec& s) { s.angle_increment = 2.0 * M_PI / 719.0 * 1.001; }},
      {"a 1e-262 rad increment (a fuzz finding)", [](LidarSpec& s) { s.angle_increment = 1e-262; }},
      {"under a microradian", [](LidarSpec& s) { s.angle_increment = 0.9e-6; }},
      {"angle_min past a turn", [](LidarSpec& s) { s.angle_min = -7.0; }},
      {"angle_min 1e300", [](LidarSpec& s) { s.angle_min = 1e300; }},
      {"mount 1e20 m away", [](LidarSpec& s) { s.mount.x = 1e20; }},
      {"mount beyond 100 m", [](LidarSpec& s) { s.mount.y = -100.5; }},
      {"mount yaw 1e17 rad", [](LidarSpec& s) { s.mount.yaw = 1e17; }},
      {"NaN mount", [](LidarSpec& s) { s.mount.x = kNaN; }},
  };
  for (const auto& [what, mutate] : cases) {
    LidarSpec spec = LidarSpec::Ust10lx();
    mutate(spec);
    ExpectInvalid(spec, what);
  }
  // The finest increment allowed.
  LidarSpec fine = LidarSpec::Ust10lx();
  fine.angle_increment = LidarSpec::kMinAngleIncrement;
  EXPECT_TRUE(fine.Validate().ok()) << fine.Validate();
  // One beam is held to the same bounds (issue 14's audit: a one-beam scan 3e-12 rad wide made
  // the resampler divide by it and loop for minutes; with no increment it had no width).
  for (double increment : {0.0, 1e-262, 3e-12, 7.0}) {
    LidarSpec single = LidarSpec::Ust10lx();
    single.beams = 1;
    single.angle_increment = increment;
    ExpectInvalid(single, "one beam, increment " + std::to_string(increment));
  }
  // Exactly a full turn (first and last beam coincide) is allowed.
  LidarSpec full = LidarSpec::Ust10lx();
  full.angle_increment = 2.0 * M_PI / 719.0;
  EXPECT_TRUE(full.Validate().ok()) << full.Validate();
}

TEST(LidarSpecTest, ValidateRejectsBadRanges) {
  const std::vector<std::pair<double, double>> bad = {{1.0, 1.0},  {2.0, 1.0},  {-0.1, 2.5},
                                                      {0.0, 0.0},  {0.0, -1.0}, {kNaN, 2.5},
                                                      {0.0, kNaN}, {0.0, kInf}, {-kInf, 2.5}};
  for (const auto& [lo, hi] : bad) {
    LidarSpec spec = LidarSpec::Ust10lx();
    spec.range_min = lo;
    spec.range_max = hi;
    ExpectInvalid(spec, "range " + std::to_string(lo) + " .. " + std::to_string(hi));
  }
  LidarSpec ok = LidarSpec::Ust10lx();
  ok.range_min = 0.05;
  ok.range_max = 0.06;
  EXPECT_TRUE(ok.Validate().ok());
}

TEST(LidarSpecTest, ValidateRejectsNonFiniteMount) {
  for (int field = 0; field < 3; ++field) {
    for (double bad : {kNaN, kInf, -kInf}) {
      LidarSpec spec = LidarSpec::Ust10lx();
      double* target = field == 0 ? &spec.mount.x : field == 1 ? &spec.mount.y : &spec.mount.yaw;
      *target = bad;
      ExpectInvalid(spec, "mount field " + std::to_string(field));
    }
  }
}

}  // namespace
}  // namespace mirage::geometry
