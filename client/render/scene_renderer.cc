#include "client/render/scene_renderer.h"

#include <cairo.h>

#include <algorithm>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "client/render/canvas.h"
#include "client/render/image_file.h"
#include "client/render/legend.h"
#include "client/render/panel_layout.h"
#include "client/render/panel_painter.h"
#include "client/render/style.h"

namespace mirage::render {
namespace {

constexpr int kMinPanelPx = 200;
constexpr int kMaxPanelPx = 8000;

// InvalidArgument unless every per-beam array of 'panel' matches its LiDAR layout.
absl::Status ValidatePanel(const HallucinationPanel& panel, size_t index) {
  const std::string where = absl::StrCat("panel ", index, ": ");
  if (absl::Status s = panel.lidar.Validate(); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(where, s.message()));
  }
  const size_t beams = static_cast<size_t>(panel.lidar.beams);
  auto check = [&](const std::vector<float>& ranges, const char* name) {
    if (ranges.empty() || ranges.size() == beams) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrCat(where, name, " has ", ranges.size(),
                                                   " ranges for a LiDAR of ", beams, " beams"));
  };
  if (absl::Status s = check(panel.scan.exits.exit, "scan.exits.exit"); !s.ok()) return s;
  if (absl::Status s = check(panel.scan.max_range, "scan.max_range"); !s.ok()) return s;
  for (const std::vector<float>& scan : panel.sampled_scans) {
    if (scan.size() != beams) return check(scan, "a sampled scan");
  }
  return absl::OkStatus();
}

// Draws the whole picture (title band, panels, separators) on 'cr'.
void DrawPicture(cairo_t* cr, const std::vector<HallucinationPanel>& panels,
                 const RenderOptions& options) {
  Canvas canvas(cr);
  const int width = ImageWidth(options, panels.size());
  const int height = ImageHeight(options);
  canvas.FillRect({0.0, 0.0, static_cast<double>(width), static_cast<double>(height)},
                  kPaperColour);
  const int title_band = TitleBandHeight(options);
  if (title_band > 0) {
    const double size =
        canvas.FitTextSize(options.title, 0.032 * options.panel_px, 0.95 * width, true);
    canvas.Text(options.title, {0.5 * width, 0.6 * title_band}, size, kInkColour,
                Canvas::HAlign::kCentre, Canvas::VAlign::kMiddle, true);
  }
  // The same legend height for every panel, so their plots line up at the same size.
  int rows = 1;
  for (const HallucinationPanel& panel : panels) {
    rows = std::max(rows, LegendRows(static_cast<int>(PanelLegend(panel).size()), kLegendColumns));
  }
  for (size_t k = 0; k < panels.size(); ++k) {
    const PanelLayout layout = LayoutPanel(options, static_cast<int>(k), rows);
    PaintPanel(canvas, panels[k], layout);
    if (k > 0) {
      const double u = layout.panel.left + 0.5;
      canvas.Line({u, layout.panel.top + 0.02 * layout.panel.height},
                  {u, layout.panel.bottom() - 0.02 * layout.panel.height}, Rgb(0xd0d0d0), 1.0);
    }
  }
}

}  // namespace

absl::Status RenderHallucination(const std::string& path,
                                 const std::vector<HallucinationPanel>& panels,
                                 const RenderOptions& options) {
  if (absl::StatusOr<ImageFormat> format = ImageFormatForPath(path); !format.ok()) {
    return format.status();
  }
  if (panels.empty()) return absl::InvalidArgumentError("no panels to render");
  if (options.panel_px < kMinPanelPx || options.panel_px > kMaxPanelPx) {
    return absl::InvalidArgumentError(absl::StrCat("panel_px must be in [", kMinPanelPx, ", ",
                                                   kMaxPanelPx, "], got ", options.panel_px));
  }
  if (static_cast<double>(options.panel_px) * static_cast<double>(panels.size()) > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat(panels.size(), " panels of ", options.panel_px,
                                                   " px exceed ", kMaxImagePx, " px in width"));
  }
  for (size_t k = 0; k < panels.size(); ++k) {
    if (absl::Status s = ValidatePanel(panels[k], k); !s.ok()) return s;
  }
  return WriteCairoImage(path, ImageWidth(options, panels.size()), ImageHeight(options),
                         [&](cairo_t* cr) { DrawPicture(cr, panels, options); });
}

}  // namespace mirage::render
