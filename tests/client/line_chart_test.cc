#include "client/render/line_chart.h"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/png_image.h"

#include "client/render/style.h"
#include "core/common/atomic_file.h"

namespace mirage::render {
namespace {

using ::mirage::testing::DecodePng;
using ::mirage::testing::ForEachPixel;
using ::mirage::testing::Near;
using ::mirage::testing::Surface;
using ::mirage::testing::TempPath;

// Two panels (success, score) of three policies, each in sync (solid) and predictive (dashed)
// mode, over six delays: the shape of scripts/link_results.sh's summary.
std::vector<LinePanel> LinkPanels() {
  const std::vector<double> delays = {0, 10, 25, 50, 100, 200};
  const char* policies[] = {"lfh-1.0", "hlsd-1.0", "dwa"};
  std::vector<LinePanel> panels(2);
  panels[0].y_label = "success";
  panels[1].y_label = "score";
  for (int p = 0; p < 3; ++p) {
    for (int mode = 0; mode < 2; ++mode) {
      LineSeries s;
      s.label = std::string(policies[p]) + (mode == 0 ? " sync" : " predictive");
      s.colour = p;
      s.dashed = mode == 1;
      for (double d : delays) {
        const double drop = (mode == 0 ? 0.004 : 0.0015) * d;
        s.x.push_back(d);
        s.y.push_back(std::max(0.0, 0.9 - 0.1 * p - drop));
      }
      panels[0].series.push_back(s);
      for (double& y : s.y) y *= 0.4;
      panels[1].series.push_back(s);
    }
  }
  return panels;
}

LineChartOptions Options(int width = 1000, int height = 600) {
  LineChartOptions options;
  options.width_px = width;
  options.height_px = height;
  options.title = "BARN over a link";
  options.x_label = "one-way delay (ms)";
  options.note = "summary.csv: 36 rows";
  return options;
}

// Pixels of 'image' near 'c'.
int CountNear(cairo_surface_t* image, const Colour& c, int tolerance) {
  int n = 0;
  ForEachPixel(image, [&](int, int, uint32_t rgb) { n += Near(rgb, c, tolerance) ? 1 : 0; });
  return n;
}

TEST(LineChartTest, DrawsAPngOfTheRequestedSizeWithEverySeriesColour) {
  const std::string path = TempPath("link.png");
  ASSERT_TRUE(RenderLineChart(path, LinkPanels(), Options()).ok());
  Surface image = DecodePng(path);
  ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 1000);
  EXPECT_EQ(cairo_image_surface_get_height(image.get()), 600);
  int paper = 0, total = 0;
  ForEachPixel(image.get(), [&](int, int, uint32_t rgb) {
    ++total;
    paper += rgb == 0xffffffu ? 1 : 0;
  });
  EXPECT_LT(paper, total * 0.97) << "blank picture";
  EXPECT_GT(paper, total * 0.5) << "not on white paper";
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(CountNear(image.get(), kSeriesColours[k], 8), 200) << "series colour " << k;
  }
  EXPECT_EQ(CountNear(image.get(), kSeriesColours[3], 8), 0) << "a fourth colour was drawn";
}

TEST(LineChartTest, DrawsSvgAndOneSidedCharts) {
  const std::string svg = TempPath("link.svg");
  ASSERT_TRUE(RenderLineChart(svg, LinkPanels(), Options()).ok());
  absl::StatusOr<std::string> text = common::ReadFile(svg);
  ASSERT_TRUE(text.ok());
  EXPECT_NE(text->find("<svg"), std::string::npos);

  // One panel, one point, no labels, log x, the smallest and a tall size.
  LinePanel single;
  single.y_label = "y";
  single.series.push_back({"", {3.0}, {7.0}, 0, false});
  LineChartOptions options = Options(100, 100);
  options.log_x = true;
  options.title.clear();
  EXPECT_TRUE(RenderLineChart(TempPath("single.png"), {single}, options).ok());
  EXPECT_TRUE(RenderLineChart(TempPath("tall.png"), LinkPanels(), Options(400, 1600)).ok());

  // Many x values: 1-2-5 ticks instead of one per value, linear and log.
  LinePanel many;
  many.y_label = "y";
  many.series.emplace_back();
  for (int k = 1; k <= 200; ++k) {
    many.series[0].x.push_back(k);
    many.series[0].y.push_back(std::sin(0.1 * k));
  }
  EXPECT_TRUE(RenderLineChart(TempPath("many.png"), {many}, Options()).ok());
  options = Options();
  options.log_x = true;
  EXPECT_TRUE(RenderLineChart(TempPath("many_log.png"), {many}, options).ok());
}

TEST(LineChartTest, BadInputIsInvalidArgumentAndLeavesTheFileAlone) {
  const std::string path = TempPath("kept.png");
  ASSERT_TRUE(common::WriteFileAtomically(path, "old").ok());
  auto expect_invalid = [&](const std::vector<LinePanel>& panels, const LineChartOptions& o,
                            const std::string& to) {
    const absl::Status s = RenderLineChart(to, panels, o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  };
  expect_invalid({}, Options(), path);
  expect_invalid(LinkPanels(), Options(99, 600), path);
  expect_invalid(LinkPanels(), Options(1000, 32768), path);
  expect_invalid(LinkPanels(), Options(), TempPath("chart.jpg"));
  LinePanel empty;
  empty.y_label = "y";
  empty.series.emplace_back();
  expect_invalid({empty}, Options(), path);
  std::vector<LinePanel> panels = LinkPanels();
  panels[1].series[2].y[3] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(panels, Options(), path);
  panels = LinkPanels();
  panels[0].series[0].y.pop_back();
  expect_invalid(panels, Options(), path);
  LineChartOptions log = Options();
  log.log_x = true;
  expect_invalid(LinkPanels(), log, path);  // x = 0
  EXPECT_EQ(*common::ReadFile(path), "old");
  EXPECT_FALSE(std::filesystem::exists(TempPath("chart.jpg")));
}

}  // namespace
}  // namespace mirage::render
