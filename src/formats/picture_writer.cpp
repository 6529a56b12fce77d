// The picture writer (picture.hpp): a cairo surface of the output's kind (an image written as PNG,
// SVG or PDF), the frames laid out on it, the bytes written through OutputFile.
#include <cairo.h>

#include <cctype>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "formats/picture_drawing.hpp"
#include "formats/picture_surface.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/output_file.hpp"

namespace posec {

namespace {

// "#rrggbb" as three channels; false for anything else.
bool parse_colour(const std::string& text, double rgb[3]) {
  if (text.size() != 7 || text[0] != '#') return false;
  for (int i = 0; i < 3; ++i) {
    const std::string hex = text.substr(1 + 2 * static_cast<std::size_t>(i), 2);
    char* end = nullptr;
    if (!std::isxdigit(static_cast<unsigned char>(hex[0])) || !std::isxdigit(static_cast<unsigned char>(hex[1]))) return false;
    const long value = std::strtol(hex.c_str(), &end, 16);
    if (end != hex.c_str() + 2) return false;
    rgb[i] = static_cast<double>(value) / 255.0;
  }
  return true;
}

class PictureWriter final : public ClipWriter {
 public:
  PictureWriter(WriteOptions options, OutputFormat format) : options_(std::move(options)), format_(format) {}

  [[nodiscard]] bool needs_whole_clips(const Skeleton&) const override { return true; }
  [[nodiscard]] bool always_needs_whole_clips() const override { return true; }
  void set_threads(unsigned threads) override { threads_ = threads; }

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    const Clip& clip = *clips.front().whole;
    const PictureOptions& o = options_.picture;
    if (clip.frame_count() == 0) throw InputError(in_file(options_.output_path, "the clip has no frames to draw"));
    std::vector<Affine> world(clip.frame_count() * skeleton.joint_count());
    evaluate_clip(skeleton, clip, 0, clip.frame_count(), world, threads_);
    const PictureClip picture{&skeleton, world, clip.frame_count(), clip.rate.seconds_per_frame()};
    const std::string bytes = draw(picture, o);
    OutputFile out(options_.output_path);
    out.write(bytes);
    out.commit();
  }

 private:
  // The frames of one picture: the sheet's cells, the overlay's frames, or the one frame.
  std::string draw(const PictureClip& clip, const PictureOptions& o) const {
    const double width = o.width;
    const double height = o.height;
    PictureSurface surface(format_, o.width, o.height, options_.output_path, options_.warnings);
    cairo_t* cr = surface.context();
    double rgb[3] = {1.0, 1.0, 1.0};
    if (o.background != "none") {
      if (!parse_colour(o.background, rgb)) {
        throw InputError(in_options(option_ref("background") + " \"" + o.background + "\": expected #rrggbb or none"));
      }
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      cairo_paint(cr);
    }
    const SkeletonPainter painter(cr, clip, o);
    if (o.sheet_columns > 0) {
      const auto cells = static_cast<std::size_t>(o.sheet_columns) * static_cast<std::size_t>(o.sheet_rows);
      const double cw = width / o.sheet_columns;
      const double ch = height / o.sheet_rows;
      for (std::size_t i = 0; i < cells; ++i) {
        const std::size_t frame = cells == 1 ? 0 : (i * (clip.frames - 1) + (cells - 1) / 2) / (cells - 1);
        const std::size_t frames[1] = {frame};
        const std::string caption = "frame " + std::to_string(frame) + "  " +
                                    format_number(static_cast<double>(frame) * clip.seconds_per_frame, 4) + " s";
        painter.draw(static_cast<double>(i % static_cast<std::size_t>(o.sheet_columns)) * cw,
                     static_cast<double>(i / static_cast<std::size_t>(o.sheet_columns)) * ch, cw, ch, frames, caption);
      }
    } else {
      std::vector<std::size_t> frames;
      if (o.overlay) {
        const std::size_t end = std::min(o.overlay->end.value_or(clip.frames), clip.frames);
        for (std::size_t f = o.overlay->first; f < end; f += o.overlay->step) frames.push_back(f);
        if (frames.empty()) {
          throw InputError(in_options(option_ref("overlay") + ": no frame of the clip's " + std::to_string(clip.frames) + " in the range"));
        }
      } else {
        if (o.frame >= clip.frames) {
          throw InputError(in_options(option_ref("frame") + " " + std::to_string(o.frame) + ": the clip has " + std::to_string(clip.frames) +
                                      " frames (0 to " + std::to_string(clip.frames - 1) + ")"));
        }
        frames.push_back(o.frame);
      }
      painter.draw(0.0, 0.0, width, height, frames, "");
    }
    return surface.finish();
  }

  WriteOptions options_;
  OutputFormat format_;
  unsigned threads_ = 1;
};

}  // namespace

std::unique_ptr<ClipWriter> make_picture_writer(const WriteOptions& options) {
  return std::make_unique<PictureWriter>(options, resolve_output_format(options.output_path, options.output_format));
}

}  // namespace posec
