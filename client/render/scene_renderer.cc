#include "client/render/scene_renderer.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <memory>
#include <new>

#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/render/canvas.h"
#include "client/render/legend.h"
#include "client/render/panel_layout.h"
#include "client/render/panel_painter.h"
#include "client/render/style.h"
#include "core/common/atomic_file.h"

namespace mirage::render {
namespace {

enum class Format { kPng, kSvg };

constexpr int kMinPanelPx = 200;
constexpr int kMaxPanelPx = 8000;
constexpr int kMaxImagePx = 32767;  // Cairo's limit for image surfaces

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// Cairo write callback: appends to the std::string behind 'closure'. Never lets an exception
// escape into C.
cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  try {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  } catch (const std::bad_alloc&) {
    return CAIRO_STATUS_NO_MEMORY;
  } catch (...) {
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

absl::Status CairoError(const char* what, cairo_status_t status) {
  return absl::InternalError(
      absl::StrCat("cairo failed to ", what, ": ", cairo_status_to_string(status)));
}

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

absl::StatusOr<std::string> EncodePng(const std::vector<HallucinationPanel>& panels,
                                      const RenderOptions& options) {
  SurfacePtr surface(cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, ImageWidth(options, panels.size()), ImageHeight(options)));
  if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("create the image", s);
  }
  {
    ContextPtr cr(cairo_create(surface.get()));
    DrawPicture(cr.get(), panels, options);
    if (cairo_status_t s = cairo_status(cr.get()); s != CAIRO_STATUS_SUCCESS) {
      return CairoError("draw", s);
    }
  }
  cairo_surface_flush(surface.get());
  std::string bytes;
  if (cairo_status_t s = cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes);
      s != CAIRO_STATUS_SUCCESS) {
    return CairoError("encode the PNG", s);
  }
  return bytes;
}

absl::StatusOr<std::string> EncodeSvg(const std::vector<HallucinationPanel>& panels,
                                      const RenderOptions& options) {
  std::string bytes;
  SurfacePtr surface(cairo_svg_surface_create_for_stream(
      AppendToString, &bytes, ImageWidth(options, panels.size()), ImageHeight(options)));
  if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("create the SVG", s);
  }
  {
    ContextPtr cr(cairo_create(surface.get()));
    DrawPicture(cr.get(), panels, options);
    if (cairo_status_t s = cairo_status(cr.get()); s != CAIRO_STATUS_SUCCESS) {
      return CairoError("draw", s);
    }
  }
  cairo_surface_finish(surface.get());  // writes the document through AppendToString
  if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("write the SVG", s);
  }
  return bytes;
}

}  // namespace

absl::Status RenderHallucination(const std::string& path,
                                 const std::vector<HallucinationPanel>& panels,
                                 const RenderOptions& options) {
  Format format;
  if (absl::EndsWithIgnoreCase(path, ".png")) {
    format = Format::kPng;
  } else if (absl::EndsWithIgnoreCase(path, ".svg")) {
    format = Format::kSvg;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("picture path must end in .png or .svg: '", path, "'"));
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
  absl::StatusOr<std::string> bytes =
      format == Format::kPng ? EncodePng(panels, options) : EncodeSvg(panels, options);
  if (!bytes.ok()) return bytes.status();
  return common::WriteFileAtomically(path, *bytes);
}

}  // namespace mirage::render
