#include "client/render/scene_renderer.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/png_image.h"

#include "client/render/panel_layout.h"
#include "client/render/style.h"
#include "core/common/atomic_file.h"
#include "core/common/rng.h"
#include "core/hallucination/hallucination_config.h"
#include "core/hallucination/hallucinator.h"
#include "core/hallucination/plan_window.h"
#include "core/robot/unicycle.h"

namespace mirage::render {
namespace {

using ::mirage::testing::DecodePng;
using ::mirage::testing::ForEachPixel;
using ::mirage::testing::Near;
using ::mirage::testing::Surface;
using ::mirage::testing::TempPath;

constexpr int kPanelPx = 600;
constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";

// A plan driven at constant (v, w) from the origin for 'length' metres (0.01 m steps).
hallucination::Plan ArcPlan(double v, double w, double length,
                            const hallucination::PlanConfig& config) {
  const robot::Twist twist{v, w};
  const double dt = 0.01 / v;
  std::vector<geometry::Pose2> poses{geometry::Pose2{}};
  for (double s = 0.0; s < length; s += v * dt) {
    poses.push_back(robot::Integrate(poses.back(), twist, dt));
  }
  hallucination::Plan plan = hallucination::PlanFromPoses(poses, config);
  plan.velocity = twist;
  plan.action = twist;
  return plan;
}

// Both techniques for one plan, as the two panels of a picture.
std::vector<HallucinationPanel> MakePanels(double v, double w) {
  const hallucination::HallucinationConfig config;
  hallucination::Hallucinator hallucinator(config);
  HallucinationPanel most;
  most.technique = data::Technique::kMostConstrained;
  most.lidar = config.lidar;
  most.footprint = config.footprint;
  most.plan = ArcPlan(v, w, 2.5, config.plan);
  most.local_goal = hallucination::LocalGoal(most.plan, config.local_goal_distance_m);
  char caption[96];
  std::snprintf(caption, sizeof(caption), "arc v = %.2f m/s, w = %.2f rad/s, %.2f m", v, w,
                most.plan.Length());
  most.caption = caption;
  hallucinator.MostConstrained(most.plan, &most.scan);

  HallucinationPanel minimal = most;
  minimal.technique = data::Technique::kMinimal;
  hallucinator.Minimal(minimal.plan, &minimal.scan);
  const int beams = config.lidar.beams;
  std::vector<float> sampled(4 * beams);
  common::Rng rng(7);
  hallucinator.SampleScans(minimal.scan, minimal.plan.velocity, 4, rng, sampled.data());
  for (int k = 0; k < 4; ++k) {
    minimal.sampled_scans.emplace_back(sampled.begin() + k * beams,
                                       sampled.begin() + (k + 1) * beams);
  }
  return {most, minimal};
}

RenderOptions Options(std::string title = "") {
  RenderOptions options;
  options.panel_px = kPanelPx;
  options.title = std::move(title);
  return options;
}

// Plan-coloured pixels in the top 'fraction' of the image (above the legends).
struct PlanPixels {
  int count = 0;
  double mean_u = 0.0;
  int u_min = 1 << 30, u_max = -1, v_min = 1 << 30, v_max = -1;
};
PlanPixels FindPlanPixels(cairo_surface_t* image, double fraction) {
  PlanPixels p;
  const int v_limit = static_cast<int>(fraction * cairo_image_surface_get_height(image));
  ForEachPixel(image, [&](int u, int v, uint32_t rgb) {
    if (v >= v_limit || !Near(rgb, kPlanColour, 6)) return;
    ++p.count;
    p.mean_u += u;
    p.u_min = std::min(p.u_min, u);
    p.u_max = std::max(p.u_max, u);
    p.v_min = std::min(p.v_min, v);
    p.v_max = std::max(p.v_max, v);
  });
  if (p.count > 0) p.mean_u /= p.count;
  return p;
}

TEST(SceneRendererTest, WritesADecodablePngOfBothPanels) {
  const std::string path = TempPath("scene_most_minimal.png");
  ASSERT_TRUE(RenderHallucination(path, MakePanels(0.5, 0.45), Options()).ok());

  const absl::StatusOr<std::string> bytes = common::ReadFile(path);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  ASSERT_EQ(bytes->compare(0, 8, kPngSignature, 8), 0);

  Surface image = DecodePng(path);
  ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 2 * kPanelPx);
  EXPECT_EQ(cairo_image_surface_get_height(image.get()), kPanelPx);

  // Not blank: the plan is drawn in its colour in both panels, over many other colours.
  std::set<uint32_t> colours;
  int left_plan = 0, right_plan = 0;
  ForEachPixel(image.get(), [&](int u, int, uint32_t rgb) {
    colours.insert(rgb);
    if (Near(rgb, kPlanColour, 6)) ++(u < kPanelPx ? left_plan : right_plan);
  });
  EXPECT_GT(colours.size(), 50u);
  EXPECT_GT(left_plan, 300);
  EXPECT_GT(right_plan, 300);
  int obstacle = 0;  // the grey region appears only in the most constrained (left) panel
  int obstacle_right = 0;
  ForEachPixel(image.get(), [&](int u, int, uint32_t rgb) {
    if (rgb == 0x9b9b9bu) ++(u < kPanelPx ? obstacle : obstacle_right);
  });
  EXPECT_GT(obstacle, 10000);
  EXPECT_LT(obstacle_right, obstacle / 20);
}

TEST(SceneRendererTest, TitleAddsABandAboveThePanels) {
  const std::string path = TempPath("scene_titled.png");
  const RenderOptions options = Options("d0.4, sample 120");
  ASSERT_TRUE(RenderHallucination(path, MakePanels(0.5, 0.45), options).ok());
  Surface image = DecodePng(path);
  ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 2 * kPanelPx);
  EXPECT_GT(TitleBandHeight(options), 0);
  EXPECT_EQ(cairo_image_surface_get_height(image.get()), kPanelPx + TitleBandHeight(options));
}

TEST(SceneRendererTest, ForwardIsUpAndLeftIsLeft) {
  // One most constrained panel per picture; the legend (which also holds the plan colour) is
  // below 75 % of the height.
  auto render = [](double w, const std::string& name) {
    std::vector<HallucinationPanel> panels = MakePanels(0.5, w);
    panels.resize(1);
    const std::string path = TempPath(name);
    EXPECT_TRUE(RenderHallucination(path, panels, Options()).ok());
    Surface image = DecodePng(path);
    EXPECT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
    return FindPlanPixels(image.get(), 0.75);
  };
  const PlanPixels straight = render(0.0, "scene_straight.png");
  ASSERT_GT(straight.count, 100);
  EXPECT_GT(straight.v_max - straight.v_min, 5 * (straight.u_max - straight.u_min));
  const PlanPixels left = render(0.7, "scene_left.png");
  const PlanPixels right = render(-0.7, "scene_right.png");
  ASSERT_GT(left.count, 100);
  ASSERT_GT(right.count, 100);
  EXPECT_LT(left.mean_u + 20.0, right.mean_u);  // turning left (w > 0) bends to the left
}

TEST(SceneRendererTest, WritesAnSvg) {
  const std::string path = TempPath("scene_most_minimal.svg");
  ASSERT_TRUE(RenderHallucination(path, MakePanels(0.5, 0.45), Options("svg")).ok());
  const absl::StatusOr<std::string> svg = common::ReadFile(path);
  ASSERT_TRUE(svg.ok()) << svg.status();
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("</svg>"), std::string::npos);
}

TEST(SceneRendererTest, UnknownExtensionIsInvalidAndWritesNothing) {
  const std::string path = TempPath("scene.jpg");
  std::filesystem::remove(path);
  const absl::Status status = RenderHallucination(path, MakePanels(0.5, 0.45), Options());
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(RenderHallucination(TempPath("scene"), MakePanels(0.5, 0.45), Options()).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(SceneRendererTest, RejectsEmptyPanelsAndMismatchedScans) {
  EXPECT_EQ(RenderHallucination(TempPath("none.png"), {}, Options()).code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<HallucinationPanel> panels = MakePanels(0.5, 0.45);
  panels[1].sampled_scans[2].pop_back();
  EXPECT_EQ(RenderHallucination(TempPath("short.png"), panels, Options()).code(),
            absl::StatusCode::kInvalidArgument);
  RenderOptions tiny = Options();
  tiny.panel_px = 10;
  EXPECT_EQ(RenderHallucination(TempPath("tiny.png"), MakePanels(0.5, 0.45), tiny).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(SceneRendererTest, FailureLeavesAnExistingFileIntact) {
  const std::string path = TempPath("scene_existing.png");
  ASSERT_TRUE(common::WriteFileAtomically(path, "old picture").ok());
  EXPECT_FALSE(RenderHallucination(path, {}, Options()).ok());
  std::vector<HallucinationPanel> panels = MakePanels(0.5, 0.45);
  panels[0].scan.exits.exit.resize(3);
  EXPECT_FALSE(RenderHallucination(path, panels, Options()).ok());
  const absl::StatusOr<std::string> contents = common::ReadFile(path);
  ASSERT_TRUE(contents.ok()) << contents.status();
  EXPECT_EQ(*contents, "old picture");
}

TEST(SceneRendererTest, DrawsSparseAndNonFinitePanels) {
  // A panel with nothing but a LiDAR, and one with NaN and infinite ranges, both still draw.
  std::vector<HallucinationPanel> panels = MakePanels(0.5, 0.45);
  panels[0] = HallucinationPanel();
  panels[1].scan.exits.exit[10] = std::nanf("");
  panels[1].scan.max_range[11] = std::numeric_limits<float>::infinity();
  panels[1].sampled_scans[0][12] = -std::numeric_limits<float>::infinity();
  panels[1].local_goal = {0.0, 0.0};
  const std::string path = TempPath("scene_sparse.png");
  ASSERT_TRUE(RenderHallucination(path, panels, Options()).ok());
  Surface image = DecodePng(path);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 2 * kPanelPx);
}

TEST(SceneRendererTest, UnwritableDirectoryIsAnErrorNotACrash) {
  const std::string path = TempPath("no_such_dir/scene.png");
  EXPECT_FALSE(RenderHallucination(path, MakePanels(0.5, 0.45), Options()).ok());
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mirage::render
