// Picture surfaces (picture_surface.hpp).
#include "formats/picture_surface.hpp"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <atomic>
#include <string_view>

#include "posec/base/error.hpp"

namespace posec {

namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

constexpr const char* kFont = "DejaVu Sans";

// The family fontconfig gave for the context's font: kFont when it is installed, another when text
// falls back, cairo's own line font when there is no font at all; empty when nothing can be told.
std::string font_family(cairo_t* cr) {
  cairo_scaled_font_t* font = cairo_get_scaled_font(cr);
  if (cairo_scaled_font_get_type(font) == CAIRO_FONT_TYPE_USER) return "cairo's built-in line font";
  if (cairo_scaled_font_get_type(font) != CAIRO_FONT_TYPE_FT) return {};
  const FT_Face face = cairo_ft_scaled_font_lock_face(font);
  std::string family = face != nullptr && face->family_name != nullptr ? face->family_name : "no font at all";
  cairo_ft_scaled_font_unlock_face(font);
  return family;
}

// Once a process: every picture would fall back alike.
void check_font(cairo_t* cr, const Warnings& warnings) {
  static std::atomic<bool> checked{false};
  if (warnings.sink == nullptr || checked.exchange(true)) return;
  const std::string family = font_family(cr);
  if (!family.empty() && !std::string_view(family).starts_with(kFont)) {
    warnings(std::string("the pictures' font, ") + kFont + ", is not installed (Debian: fonts-dejavu-core); their text is in " +
             family + " instead");
  }
}

}  // namespace

PictureSurface::PictureSurface(OutputFormat format, int width, int height, const std::string& output_name,
                               const Warnings& warnings)
    : format_(format), name_(output_name) {
  if (format == OutputFormat::Png) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  } else if (format == OutputFormat::Svg) {
    surface_ = cairo_svg_surface_create_for_stream(&append_bytes, bytes_.get(), width, height);
  } else {
    surface_ = cairo_pdf_surface_create_for_stream(&append_bytes, bytes_.get(), width, height);
    // A fixed date, so that the same input gives the same bytes.
    cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    throw InputError(in_file(name_, "cannot make the picture: " + why));
  }
  context_ = cairo_create(surface_);
  cairo_select_font_face(context_, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  check_font(context_, warnings);
}

PictureSurface::~PictureSurface() {
  if (context_ != nullptr) cairo_destroy(context_);
  cairo_surface_destroy(surface_);
}

std::string PictureSurface::finish() {
  cairo_destroy(context_);
  context_ = nullptr;
  if (format_ == OutputFormat::Png) {
    cairo_surface_flush(surface_);
    cairo_surface_write_to_png_stream(surface_, &append_bytes, bytes_.get());
  } else {
    cairo_surface_finish(surface_);
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    throw InputError(in_file(name_, std::string("cannot draw the picture: ") + cairo_status_to_string(cairo_surface_status(surface_))));
  }
  return *bytes_;
}

}  // namespace posec
