// The four planners shipped in models/ load, are what their names say, and steer sensibly on
// inputs like the ones they will see: the LfH models on the runtime-hallucinated corridor of a
// turn (what their deployment feeds them), the HLSD models on an open field.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/hallucination/hallucinator.h"
#include "core/nn/model.h"
#include "proto/convert/model_file.h"

namespace mirage {
namespace {

struct Shipped {
  std::string name;
  data::Technique technique;
  std::string dataset;
};

const std::vector<Shipped>& AllShipped() {
  static const std::vector<Shipped> all = {{"lfh-0.4", data::Technique::kMostConstrained, "d0.4"},
                                           {"lfh-1.0", data::Technique::kMostConstrained, "d1.0"},
                                           {"hlsd-0.4", data::Technique::kMinimal, "d0.4"},
                                           {"hlsd-1.0", data::Technique::kMinimal, "d1.0"}};
  return all;
}

TEST(ShippedModelsTest, EveryModelLoadsAndSaysWhatItIs) {
  for (const Shipped& s : AllShipped()) {
    const std::string path = std::string(MIRAGE_SOURCE_DIR) + "/models/" + s.name + ".model";
    absl::StatusOr<nn::Model> m = proto_convert::ReadModelFile(path);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ(m->name, s.name);
    EXPECT_EQ(m->provenance.technique, s.technique) << s.name;
    EXPECT_EQ(m->provenance.dataset, s.dataset) << s.name;
    EXPECT_EQ(m->encoding.lidar.beams, 720);
    EXPECT_EQ(m->mlp.architecture().inputs, 722);
    EXPECT_GT(m->provenance.best_epoch, 0);
  }
}

nn::Model Load(const std::string& name) {
  return *proto_convert::ReadModelFile(std::string(MIRAGE_SOURCE_DIR) + "/models/" + name +
                                       ".model");
}

// The LfH scan and local goal of a plan driving (v, w) for 8 s.
void Corridor(double v, double w, std::vector<float>* scan, geometry::Vec2* goal) {
  std::vector<geometry::Pose2> poses{geometry::Pose2{}};
  for (int k = 0; k < 400; ++k) poses.push_back(robot::Integrate(poses.back(), {v, w}, 0.02));
  hallucination::PlanConfig pc;
  std::vector<geometry::Pose2> cut;
  double length = 0.0;
  for (size_t k = 0; k < poses.size() && length < pc.horizon_length_m; ++k) {
    if (k > 0) length += (poses[k].Position() - poses[k - 1].Position()).Norm();
    cut.push_back(poses[k]);
  }
  const hallucination::Plan plan = hallucination::PlanFromPoses(cut, pc);
  hallucination::Hallucinator h(hallucination::HallucinationConfig{});
  hallucination::HallucinatedScan out;
  h.MostConstrained(plan, &out);
  *scan = out.exits.exit;
  *goal = hallucination::LocalGoal(plan, 1.5);
}

TEST(ShippedModelsTest, LfhModelsSteerAlongAHallucinatedCorridor) {
  std::vector<float> left_scan, right_scan, straight_scan;
  geometry::Vec2 left_goal, right_goal, straight_goal;
  Corridor(0.4, 0.8, &left_scan, &left_goal);
  Corridor(0.4, -0.8, &right_scan, &right_goal);
  Corridor(0.4, 0.0, &straight_scan, &straight_goal);
  for (const char* name : {"lfh-0.4", "lfh-1.0"}) {
    const nn::Model m = Load(name);
    nn::Predictor p(m);
    const robot::Twist left = p.Predict(left_scan.data(), left_goal, {0.4, 0.8});
    const robot::Twist right = p.Predict(right_scan.data(), right_goal, {0.4, -0.8});
    const robot::Twist straight = p.Predict(straight_scan.data(), straight_goal, {0.4, 0.0});
    EXPECT_GT(left.w, 0.3) << name << ": a corridor bending left turns left";
    EXPECT_LT(right.w, -0.3) << name << ": a corridor bending right turns right";
    EXPECT_LT(std::abs(straight.w), 0.3) << name << ": a straight corridor goes straight";
    EXPECT_GT(straight.v, 0.1) << name;
  }
}

TEST(ShippedModelsTest, HlsdModelsFollowTheGoalInAnOpenField) {
  const std::vector<float> open(720, 2.5f);  // nothing within range
  for (const char* name : {"hlsd-0.4", "hlsd-1.0"}) {
    const nn::Model m = Load(name);
    nn::Predictor p(m);
    const robot::Twist left = p.Predict(open.data(), {0.0, 1.0}, {0.4, 0.0});
    const robot::Twist right = p.Predict(open.data(), {0.0, -1.0}, {0.4, 0.0});
    const robot::Twist ahead = p.Predict(open.data(), {1.0, 0.0}, {0.4, 0.0});
    EXPECT_GT(left.w, 0.3) << name << ": a goal to the left turns left";
    EXPECT_LT(right.w, -0.3) << name << ": a goal to the right turns right";
    EXPECT_LT(std::abs(ahead.w), std::abs(left.w)) << name;
    EXPECT_GT(ahead.v, 0.1) << name << ": an open field ahead drives forward";
  }
}

}  // namespace
}  // namespace mirage
