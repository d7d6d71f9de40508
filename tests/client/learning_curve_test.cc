#include "client/render/learning_curve.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "tests/support/png_image.h"

#include "client/render/style.h"
#include "core/common/atomic_file.h"
#include "core/nn/training_history.h"

namespace mirage::render {
namespace {

using ::mirage::testing::DecodePng;
using ::mirage::testing::ForEachPixel;
using ::mirage::testing::Near;
using ::mirage::testing::Surface;
using ::mirage::testing::TempPath;

constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";

// 'epochs' epochs of decreasing losses (validation rising again after epoch 25),
// the learning rate dropping from 1e-3 to 5e-4 at epoch 15, best epoch 25, stopped early.
nn::TrainingHistory MakeHistory(int epochs = 30) {
  nn::TrainingHistory history;
  for (int k = 1; k <= epochs; ++k) {
    nn::EpochStats e;
    e.epoch = k;
    e.train_loss = 0.5 * std::exp(-0.15 * k) + 0.004;
    e.val_loss = 0.6 * std::exp(-0.15 * k) + 0.012 + (k > 25 ? 0.003 * (k - 25) : 0.0);
    e.learning_rate = k < 15 ? 1e-3 : 5e-4;
    e.seconds = 2.5;
    history.epochs.push_back(e);
  }
  history.best_epoch = std::min(epochs, 25);
  history.stopped_early = true;
  return history;
}

LearningCurveOptions Options(int width = 1000, int height = 600) {
  LearningCurveOptions options;
  options.width_px = width;
  options.height_px = height;
  options.title = "lfh-d0.4: learning curve";
  return options;
}

struct PixelCounts {
  size_t colours = 0;
  int train = 0;
  int val = 0;
};

PixelCounts CountPixels(cairo_surface_t* image) {
  std::set<uint32_t> colours;
  PixelCounts counts;
  ForEachPixel(image, [&](int, int, uint32_t rgb) {
    colours.insert(rgb);
    if (Near(rgb, kTrainLossColour, 6)) ++counts.train;
    if (Near(rgb, kValLossColour, 6)) ++counts.val;
  });
  counts.colours = colours.size();
  return counts;
}

TEST(LearningCurveTest, WritesADecodablePngOfBothCurves) {
  const std::string path = TempPath("curve.png");
  const absl::Status status = RenderLearningCurve(path, MakeHistory(), Options(1000, 600));
  ASSERT_TRUE(status.ok()) << status;

  const absl::StatusOr<std::string> bytes = common::ReadFile(path);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  ASSERT_EQ(bytes->compare(0, 8, kPngSignature, 8), 0);
  Surface image = DecodePng(path);
  ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 1000);
  EXPECT_EQ(cairo_image_surface_get_height(image.get()), 600);

  // Not blank: both curves in their colours (far more than the legend swatches hold), over
  // the many shades of text, grid and antialiasing.
  const PixelCounts counts = CountPixels(image.get());
  EXPECT_GT(counts.colours, 50u);
  EXPECT_GT(counts.train, 400);
  EXPECT_GT(counts.val, 400);
}

TEST(LearningCurveTest, HonoursTheRequestedSize) {
  const std::string path = TempPath("curve_small.png");
  ASSERT_TRUE(RenderLearningCurve(path, MakeHistory(), Options(640, 360)).ok());
  Surface image = DecodePng(path);
  ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 640);
  EXPECT_EQ(cairo_image_surface_get_height(image.get()), 360);
}

TEST(LearningCurveTest, WritesAnSvg) {
  const std::string path = TempPath("curve.svg");
  ASSERT_TRUE(RenderLearningCurve(path, MakeHistory(), Options()).ok());
  const absl::StatusOr<std::string> svg = common::ReadFile(path);
  ASSERT_TRUE(svg.ok()) << svg.status();
  EXPECT_NE(svg->find("<svg"), std::string::npos);
  EXPECT_NE(svg->find("</svg>"), std::string::npos);
}

TEST(LearningCurveTest, DrawsOneEpochAndLongRuns) {
  for (int epochs : {1, 2, 500}) {
    const std::string path = TempPath("curve_" + std::to_string(epochs) + ".png");
    ASSERT_TRUE(RenderLearningCurve(path, MakeHistory(epochs), Options()).ok()) << epochs;
    Surface image = DecodePng(path);
    ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
    const PixelCounts counts = CountPixels(image.get());
    EXPECT_GT(counts.train, 20) << epochs;  // at least the markers
    EXPECT_GT(counts.val, 20) << epochs;
  }
}

TEST(LearningCurveTest, DrawsExtremeRangesAndDenseSchedules) {
  // A learning rate that decays every epoch, losses over hundreds of decades, and a run whose
  // losses hardly change; none stops early.
  nn::TrainingHistory decaying = MakeHistory(200);
  nn::TrainingHistory wide = MakeHistory(40);
  nn::TrainingHistory flat = MakeHistory(12);
  for (size_t k = 0; k < decaying.epochs.size(); ++k) {
    decaying.epochs[k].learning_rate = 1e-3 * std::pow(0.98, static_cast<double>(k));
  }
  for (size_t k = 0; k < wide.epochs.size(); ++k) {
    wide.epochs[k].train_loss = std::pow(10.0, 300.0 - 15.0 * static_cast<double>(k));
  }
  for (nn::EpochStats& e : flat.epochs) e.train_loss = e.val_loss = 0.0421;
  for (nn::TrainingHistory* history : {&decaying, &wide, &flat}) history->stopped_early = false;
  int index = 0;
  for (const nn::TrainingHistory* history : {&decaying, &wide, &flat}) {
    const std::string path = TempPath("curve_extreme_" + std::to_string(index++) + ".png");
    ASSERT_TRUE(RenderLearningCurve(path, *history, Options()).ok()) << path;
    Surface image = DecodePng(path);
    ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
    EXPECT_GT(CountPixels(image.get()).train, 20) << path;
  }
}

TEST(LearningCurveTest, EmptyHistoryIsInvalidAndWritesNothing) {
  const std::string path = TempPath("curve_empty.png");
  std::filesystem::remove(path);
  const absl::Status status = RenderLearningCurve(path, nn::TrainingHistory(), Options());
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(LearningCurveTest, UnknownExtensionIsInvalidAndWritesNothing) {
  const std::string path = TempPath("curve.jpg");
  std::filesystem::remove(path);
  const absl::Status status = RenderLearningCurve(path, MakeHistory(), Options());
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(RenderLearningCurve(TempPath("curve"), MakeHistory(), Options()).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(LearningCurveTest, NonPositiveSizesAreInvalid) {
  for (const auto& [w, h] : {std::pair{0, 600}, std::pair{1000, 0}, std::pair{-5, 600}}) {
    const std::string path = TempPath("curve_size.png");
    std::filesystem::remove(path);
    EXPECT_EQ(RenderLearningCurve(path, MakeHistory(), Options(w, h)).code(),
              absl::StatusCode::kInvalidArgument)
        << w << " x " << h;
    EXPECT_FALSE(std::filesystem::exists(path));
  }
  // Tiny but positive sizes still draw.
  EXPECT_TRUE(RenderLearningCurve(TempPath("curve_tiny.png"), MakeHistory(), Options(8, 8)).ok());
}

TEST(LearningCurveTest, SkipsNonFiniteAndNonPositiveLosses) {
  nn::TrainingHistory history = MakeHistory();
  history.epochs[0].train_loss = std::nan("");
  history.epochs[3].val_loss = std::numeric_limits<double>::infinity();
  history.epochs[4].train_loss = 0.0;
  history.epochs[5].val_loss = -1.0;
  history.epochs[6].train_loss = -std::numeric_limits<double>::infinity();
  history.epochs[7].learning_rate = std::nan("");
  history.epochs[8].seconds = std::nan("");
  history.epochs[24].val_loss = std::nan("");  // the best epoch's
  for (const char* name : {"curve_nan.png", "curve_nan.svg"}) {
    const absl::Status status = RenderLearningCurve(TempPath(name), history, Options());
    EXPECT_TRUE(status.ok()) << name << ": " << status;
  }
  // Nothing drawable at all, and a best epoch that names no entry.
  for (nn::EpochStats& e : history.epochs) e.train_loss = e.val_loss = std::nan("");
  history.best_epoch = 99;
  const std::string path = TempPath("curve_all_nan.png");
  ASSERT_TRUE(RenderLearningCurve(path, history, Options()).ok());
  Surface image = DecodePng(path);
  EXPECT_EQ(cairo_image_surface_get_width(image.get()), 1000);
}

TEST(LearningCurveTest, FailureLeavesAnExistingFileIntact) {
  const std::string path = TempPath("curve_existing.png");
  ASSERT_TRUE(common::WriteFileAtomically(path, "old picture").ok());
  EXPECT_FALSE(RenderLearningCurve(path, nn::TrainingHistory(), Options()).ok());
  EXPECT_FALSE(RenderLearningCurve(path, MakeHistory(), Options(0, 0)).ok());
  const absl::StatusOr<std::string> contents = common::ReadFile(path);
  ASSERT_TRUE(contents.ok()) << contents.status();
  EXPECT_EQ(*contents, "old picture");
}

TEST(LearningCurveTest, UnwritableDirectoryIsAnErrorNotACrash) {
  const std::string path = TempPath("no_such_dir/curve.png");
  EXPECT_FALSE(RenderLearningCurve(path, MakeHistory(), Options()).ok());
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mirage::render
