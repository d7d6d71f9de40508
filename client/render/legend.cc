#include "client/render/legend.h"

#include <algorithm>

namespace mirage::render {
namespace {

constexpr double kRowPitch = 1.6;  // row height, in label heights
constexpr double kPadding = 0.8;   // frame padding, in label heights

void DrawSwatch(Canvas& canvas, const LegendEntry& e, const PixelRect& box) {
  const double mid = box.top + 0.5 * box.height;
  const PixelPoint left{box.left, mid}, right{box.right(), mid};
  const double u = canvas.unit();
  const double dot = std::max(0.16 * box.height, 2.0);
  switch (e.swatch) {
    case LegendEntry::Swatch::kLine:
      canvas.Line(left, right, e.colour, e.width * u);
      break;
    case LegendEntry::Swatch::kDashedLine:
      canvas.Line(left, right, e.colour, e.width * u, {4.0 * u, 3.0 * u});
      break;
    case LegendEntry::Swatch::kArrow:
      canvas.Arrow(left, right, e.colour, e.width * u, std::max(3.5 * e.width, 8.0) * u);
      break;
    case LegendEntry::Swatch::kArea: {
      const PixelRect area{box.left, box.top + 0.15 * box.height, box.width, 0.7 * box.height};
      canvas.FillRect(area, e.colour);
      if (e.edge_width > 0.0) canvas.StrokeRect(area, e.edge, e.edge_width * u);
      break;
    }
    case LegendEntry::Swatch::kMarker:
      canvas.Dot({box.left + 0.5 * box.width, mid}, 1.4 * dot + 1.5 * u, kPaperColour);
      canvas.Dot({box.left + 0.5 * box.width, mid}, 1.4 * dot, e.colour);
      break;
    case LegendEntry::Swatch::kDot:
      for (int k = 0; k < 3; ++k) {
        canvas.Dot({box.left + box.width * (0.2 + 0.3 * k), mid}, dot, e.colour);
      }
      break;
    case LegendEntry::Swatch::kHollowDot:
      for (int k = 0; k < 3; ++k) {
        canvas.Ring({box.left + box.width * (0.2 + 0.3 * k), mid}, dot, e.colour, u);
      }
      break;
    case LegendEntry::Swatch::kDots: {
      const size_t n = std::max<size_t>(e.colours.size(), 1);
      for (size_t k = 0; k < e.colours.size(); ++k) {
        const double f = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
        canvas.Dot({box.left + box.width * f, mid}, dot, e.colours[k]);
      }
      break;
    }
  }
}

}  // namespace

double LegendHeight(int rows, double font_px) {
  return (rows * kRowPitch + 2.0 * kPadding - (kRowPitch - 1.0)) * font_px;
}

int LegendRows(int count, int columns) {
  columns = std::max(columns, 1);
  return (std::max(count, 0) + columns - 1) / columns;
}

void DrawLegend(Canvas& canvas, const PixelRect& rect, const std::vector<LegendEntry>& entries,
                int columns, double font_px) {
  canvas.FillRect(rect, kPaperColour.WithAlpha(0.92));
  canvas.StrokeRect(rect, Rgb(0xc8c8c8), 1.0);
  columns = std::max(columns, 1);
  const int rows = LegendRows(static_cast<int>(entries.size()), columns);
  const double pad = kPadding * font_px;
  const double column_width = (rect.width - 2.0 * pad) / columns;
  const double swatch_width = 2.4 * font_px;
  const double gap = 0.6 * font_px;
  for (size_t k = 0; k < entries.size(); ++k) {
    const int column = static_cast<int>(k) / std::max(rows, 1);
    const int row = static_cast<int>(k) % std::max(rows, 1);
    const double left = rect.left + pad + column * column_width;
    const double top = rect.top + pad + row * kRowPitch * font_px;
    DrawSwatch(canvas, entries[k], {left, top, swatch_width, font_px});
    const double label_left = left + swatch_width + gap;
    const double room = column_width - swatch_width - 2.0 * gap;
    const double size = canvas.FitTextSize(entries[k].label, font_px, room);
    canvas.Text(entries[k].label, {label_left, top + 0.5 * font_px}, size, kInkColour,
                Canvas::HAlign::kLeft, Canvas::VAlign::kMiddle);
  }
}

}  // namespace mirage::render
