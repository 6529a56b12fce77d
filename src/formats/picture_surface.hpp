// A cairo surface of one of the picture formats (an image for PNG, a stream for SVG and PDF), and
// the file's bytes once drawn: what the picture and the plot writers draw on.
#pragma once

#include <cairo.h>

#include <memory>
#include <string>

#include "posec/base/error.hpp"
#include "posec/formats/formats.hpp"

namespace posec {

class PictureSurface {
 public:
  // Throws InputError (naming `output_name`) when cairo cannot make it. Its text is in DejaVu Sans;
  // where that font is missing, the first surface of the process says so to `warnings`.
  PictureSurface(OutputFormat format, int width, int height, const std::string& output_name,
                 const Warnings& warnings = {});
  ~PictureSurface();
  PictureSurface(const PictureSurface&) = delete;
  PictureSurface& operator=(const PictureSurface&) = delete;

  [[nodiscard]] cairo_t* context() const { return context_; }
  // Ends the drawing and gives the file's bytes; the context is gone after.
  [[nodiscard]] std::string finish();

 private:
  OutputFormat format_;
  std::string name_;
  // Declared before the surface, which writes into it while it lives (SVG, PDF).
  std::unique_ptr<std::string> bytes_ = std::make_unique<std::string>();
  cairo_surface_t* surface_ = nullptr;
  cairo_t* context_ = nullptr;
};

}  // namespace posec
