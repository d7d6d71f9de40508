#ifndef MIRAGE_CLIENT_RENDER_IMAGE_FILE_H_
#define MIRAGE_CLIENT_RENDER_IMAGE_FILE_H_

#include <cairo.h>

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace mirage::render {

enum class ImageFormat { kPng, kSvg };

// The largest width or height, pixels, of a picture (Cairo's limit for image surfaces).
inline constexpr int kMaxImagePx = 32767;

// PNG for a path ending in ".png", SVG for ".svg" (either case), else InvalidArgument.
absl::StatusOr<ImageFormat> ImageFormatForPath(const std::string& path);

// The bytes of a width x height picture (pixels; points for SVG) drawn by 'draw' on a fresh
// Cairo context. PNGs are opaque RGB. InvalidArgument for sizes outside [1, kMaxImagePx],
// Internal when Cairo fails.
absl::StatusOr<std::string> EncodeCairoImage(ImageFormat format, int width, int height,
                                             const std::function<void(cairo_t*)>& draw);

// Encodes the picture in the format named by the extension of 'path' and writes it atomically
// (an existing file is left as it was on any failure).
absl::Status WriteCairoImage(const std::string& path, int width, int height,
                             const std::function<void(cairo_t*)>& draw);

}  // namespace mirage::render

#endif  // MIRAGE_CLIENT_RENDER_IMAGE_FILE_H_
