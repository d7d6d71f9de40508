#ifndef MIRAGE_CLIENT_RENDER_LEARNING_CURVE_H_
#define MIRAGE_CLIENT_RENDER_LEARNING_CURVE_H_

#include <string>

#include "absl/status/status.h"
#include "client/render/style.h"
#include "core/nn/training_history.h"

namespace mirage::render {

// The colours of the two loss curves (after matplotlib's tab10 blue and orange).
inline constexpr Colour kTrainLossColour = Rgb(0x1f77b4);
inline constexpr Colour kValLossColour = Rgb(0xff7f0e);

// Picture settings: the image size in pixels (SVG: points), and a title drawn above the plot
// when not empty.
struct LearningCurveOptions {
  int width_px = 1000;
  int height_px = 600;
  std::string title;
};

// Draws train and validation loss per epoch (log-scale y axis) to 'path': PNG when it ends in
// ".png", SVG when it ends in ".svg". Marks the best epoch (the kept weights) and the epochs
// where the learning rate changed, with axes, ticks, labels, a legend and a footer with the
// total training time and whether training stopped early. Written atomically. InvalidArgument
// for an empty history, an unknown extension or sizes outside [1, 32767]; non-finite or
// non-positive losses are skipped (not drawn).
absl::Status RenderLearningCurve(const std::string& path, const nn::TrainingHistory& history,
                                 const LearningCurveOptions& options);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_LEARNING_CURVE_H_
