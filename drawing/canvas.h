#pragma once
// A cairo drawing surface chosen by the output file's extension: .png (raster), .svg or .pdf
// (vector). Any other extension is an error before anything is drawn or written. The file
// appears only when Finish succeeds (written beside it, then renamed into place).
#include <cairo.h>

#include <memory>
#include <string>

#include "core/status.h"

namespace affordance::drawing {

enum class FileFormat { kPng, kSvg, kPdf };

// By extension, case-insensitive; InvalidArgument names the extensions that can be written.
core::StatusOr<FileFormat> FormatForPath(const std::string& path);

class Canvas {
 public:
  // A width x height (pixels, or points for SVG/PDF) canvas that Finish writes to `path`.
  static core::StatusOr<std::unique_ptr<Canvas>> Create(const std::string& path, int width,
                                                        int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Flushes and writes the file; NotFound/Internal when it cannot be written.
  core::Status Finish();

 private:
  Canvas() = default;
  std::string path_, partial_path_;
  FileFormat format_ = FileFormat::kPng;
  int width_ = 0, height_ = 0;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  bool finished_ = false;
};

}  // namespace affordance::drawing
