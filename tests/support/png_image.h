#ifndef MIRAGE_TESTS_SUPPORT_PNG_IMAGE_H_
#define MIRAGE_TESTS_SUPPORT_PNG_IMAGE_H_

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "gtest/gtest.h"

namespace mirage::testing {

// A decoded image; null-safe to destroy.
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// Decodes a PNG with Cairo (check cairo_surface_status for errors).
inline Surface DecodePng(const std::string& path) {
  return Surface(cairo_image_surface_create_from_png(path.c_str()));
}

// Calls f(u, v, 0xRRGGBB) for every pixel of a decoded RGB24 / ARGB32 image.
template <typename F>
void ForEachPixel(cairo_surface_t* image, F&& f) {
  cairo_surface_flush(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  for (int v = 0; v < cairo_image_surface_get_height(image); ++v) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + v * stride);
    for (int u = 0; u < cairo_image_surface_get_width(image); ++u) f(u, v, row[u] & 0xffffffu);
  }
}

// True when pixel 0xRRGGBB is within 'tolerance' (0..255 per channel) of colour 'c', any type
// with r, g, b in [0, 1].
template <typename C>
bool Near(uint32_t rgb, const C& c, int tolerance) {
  const int r = static_cast<int>((rgb >> 16) & 0xff), g = static_cast<int>((rgb >> 8) & 0xff),
            b = static_cast<int>(rgb & 0xff);
  return std::abs(r - static_cast<int>(std::lround(c.r * 255))) <= tolerance &&
         std::abs(g - static_cast<int>(std::lround(c.g * 255))) <= tolerance &&
         std::abs(b - static_cast<int>(std::lround(c.b * 255))) <= tolerance;
}

// A path under the test temp dir.
inline std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

}  // namespace mirage::testing

#endif  // MIRAGE_TESTS_SUPPORT_PNG_IMAGE_H_
