#ifndef MIRAGE_CLIENT_RENDER_STYLE_H_
#define MIRAGE_CLIENT_RENDER_STYLE_H_

namespace mirage::render {

// An sRGB colour, components in [0, 1], with opacity 'alpha' (1 = opaque).
struct Colour {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double alpha = 1.0;

  constexpr Colour WithAlpha(double a) const { return {r, g, b, a}; }
};

// The opaque colour 0xRRGGBB. Each channel is exactly representable, so an opaque fill with it
// gives pixels of exactly these 8-bit values.
constexpr Colour Rgb(unsigned hex) {
  return {((hex >> 16) & 0xffu) / 255.0, ((hex >> 8) & 0xffu) / 255.0, (hex & 0xffu) / 255.0, 1.0};
}

// The palette of the hallucination pictures (colours after matplotlib's tab10).
inline constexpr Colour kPaperColour = Rgb(0xffffff);
inline constexpr Colour kInkColour = Rgb(0x1a1a1a);       // text, robot, sensor, walls
inline constexpr Colour kMutedInkColour = Rgb(0x555555);  // ticks, secondary text
inline constexpr Colour kGridColour = Rgb(0x000000).WithAlpha(0.09);
inline constexpr Colour kObstacleColour = Rgb(0x9b9b9b);   // most constrained C*_obst
inline constexpr Colour kSweptFillColour = Rgb(0xeef4fb);  // C*_free
inline constexpr Colour kSweptEdgeColour = Rgb(0x7f9cbf);
inline constexpr Colour kFootprintColour = Rgb(0x5b7fa6).WithAlpha(0.75);
inline constexpr Colour kPlanColour = Rgb(0x0057d9);
inline constexpr Colour kGoalColour = Rgb(0x1a9641);
inline constexpr Colour kRangeColour = Rgb(0x666666).WithAlpha(0.7);  // range circle, FOV
inline constexpr Colour kScanColour = Rgb(0xd62728);                  // LfH scan, HLSD min envelope
inline constexpr Colour kMaxRangeColour = Rgb(0x0f8b8d);              // HLSD max envelope
inline constexpr Colour kSampleColours[] = {Rgb(0xff7f0e), Rgb(0x9467bd), Rgb(0x8c564b),
                                            Rgb(0xe377c2)};
inline constexpr int kSampleColourCount = 4;

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_STYLE_H_
