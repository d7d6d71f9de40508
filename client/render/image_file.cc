#include "client/render/image_file.h"

#include <cairo-svg.h>

#include <memory>
#include <new>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/atomic_file.h"

namespace mirage::render {
namespace {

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

// Runs 'draw' on a new context over 'surface' and reports any drawing error.
absl::Status Draw(cairo_surface_t* surface, const std::function<void(cairo_t*)>& draw) {
  ContextPtr cr(cairo_create(surface));
  draw(cr.get());
  if (cairo_status_t s = cairo_status(cr.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("draw", s);
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ImageFormat> ImageFormatForPath(const std::string& path) {
  if (absl::EndsWithIgnoreCase(path, ".png")) return ImageFormat::kPng;
  if (absl::EndsWithIgnoreCase(path, ".svg")) return ImageFormat::kSvg;
  return absl::InvalidArgumentError(
      absl::StrCat("picture path must end in .png or .svg: '", path, "'"));
}

absl::StatusOr<std::string> EncodeCairoImage(ImageFormat format, int width, int height,
                                             const std::function<void(cairo_t*)>& draw) {
  if (width < 1 || height < 1 || width > kMaxImagePx || height > kMaxImagePx) {
    return absl::InvalidArgumentError(absl::StrCat("picture size must be in [1, ", kMaxImagePx,
                                                   "] px, got ", width, " x ", height));
  }
  std::string bytes;
  if (format == ImageFormat::kPng) {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
    if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
      return CairoError("create the image", s);
    }
    if (absl::Status s = Draw(surface.get(), draw); !s.ok()) return s;
    cairo_surface_flush(surface.get());
    if (cairo_status_t s = cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes);
        s != CAIRO_STATUS_SUCCESS) {
      return CairoError("encode the PNG", s);
    }
    return bytes;
  }
  SurfacePtr surface(cairo_svg_surface_create_for_stream(AppendToString, &bytes, width, height));
  if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("create the SVG", s);
  }
  if (absl::Status s = Draw(surface.get(), draw); !s.ok()) return s;
  cairo_surface_finish(surface.get());  // writes the document through AppendToString
  if (cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) {
    return CairoError("write the SVG", s);
  }
  return bytes;
}

absl::Status WriteCairoImage(const std::string& path, int width, int height,
                             const std::function<void(cairo_t*)>& draw) {
  absl::StatusOr<ImageFormat> format = ImageFormatForPath(path);
  if (!format.ok()) return format.status();
  absl::StatusOr<std::string> bytes = EncodeCairoImage(*format, width, height, draw);
  if (!bytes.ok()) return bytes.status();
  return common::WriteFileAtomically(path, *bytes);
}

}  // namespace mirage::render
