#include "drawing/canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

namespace affordance::drawing {

core::StatusOr<FileFormat> FormatForPath(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".png") return FileFormat::kPng;
  if (extension == ".svg") return FileFormat::kSvg;
  if (extension == ".pdf") return FileFormat::kPdf;
  return core::InvalidArgument("cannot write '" + (extension.empty() ? path : extension) +
                               "' pictures: name the file .png, .svg or .pdf");
}

core::StatusOr<std::unique_ptr<Canvas>> Canvas::Create(const std::string& path, int width,
                                                       int height) {
  AFF_ASSIGN_OR_RETURN(const FileFormat format, FormatForPath(path));
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    return core::InvalidArgument("canvas size must be within 1..16384 pixels");
  }
  std::unique_ptr<Canvas> canvas(new Canvas());
  canvas->path_ = path;
  canvas->partial_path_ = path + ".partial";
  canvas->format_ = format;
  canvas->width_ = width;
  canvas->height_ = height;
  switch (format) {
    case FileFormat::kPng:
      canvas->surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
      break;
    case FileFormat::kSvg:
      canvas->surface_ = cairo_svg_surface_create(canvas->partial_path_.c_str(), width, height);
      break;
    case FileFormat::kPdf:
      canvas->surface_ = cairo_pdf_surface_create(canvas->partial_path_.c_str(), width, height);
      break;
  }
  if (cairo_surface_status(canvas->surface_) != CAIRO_STATUS_SUCCESS) {
    return core::NotFound("cannot create " + canvas->partial_path_ + ": " +
                          cairo_status_to_string(cairo_surface_status(canvas->surface_)));
  }
  canvas->cr_ = cairo_create(canvas->surface_);
  return canvas;
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) {
    cairo_surface_finish(surface_);
    cairo_surface_destroy(surface_);
  }
  if (!finished_) std::remove(partial_path_.c_str());
}

core::Status Canvas::Finish() {
  cairo_status_t status = cairo_status(cr_);
  if (status == CAIRO_STATUS_SUCCESS && format_ == FileFormat::kPng) {
    status = cairo_surface_write_to_png(surface_, partial_path_.c_str());
  }
  cairo_destroy(cr_);
  cr_ = nullptr;
  cairo_surface_finish(surface_);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  if (status != CAIRO_STATUS_SUCCESS) {
    return core::NotFound("cannot write " + path_ + ": " + cairo_status_to_string(status));
  }
  std::error_code error;
  std::filesystem::rename(partial_path_, path_, error);
  if (error) return core::NotFound("cannot write " + path_ + ": " + error.message());
  finished_ = true;
  return core::Status::Ok();
}

}  // namespace affordance::drawing
