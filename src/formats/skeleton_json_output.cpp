// The skeleton JSON writer as a clip writer: the skeleton, and with a pose file path, the clip
// written whole beside it (both complete before either is renamed into place).
#include "posec/base/number_format.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {

class SkeletonJsonOutput final : public ClipWriter {
 public:
  explicit SkeletonJsonOutput(const WriteOptions& options) : options_(options) {}

  [[nodiscard]] bool needs_whole_clips(const Skeleton&) const override { return true; }
  [[nodiscard]] bool always_needs_whole_clips() const override { return true; }
  [[nodiscard]] bool reads_frames() const override { return !options_.poses_path.empty(); }
  void set_threads(unsigned) override {}

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    OutputFile out(options_.output_path);
    out.write(write_skeleton_json(skeleton));
    if (options_.poses_path.empty()) {
      out.commit();
      return;
    }
    const Clip& clip = *clips.front().whole;
    OutputFile poses(options_.poses_path);
    if (lower_extension(options_.poses_path) == "json") {
      write_pose_json(poses, skeleton, clip, options_.csv.precision);
    } else {
      warn_of_a_lost_rate(clip);
      write_pose_csv(poses, skeleton, clip, options_.csv.precision);
    }
    out.commit();
    poses.commit();
  }

 private:
  // A pose CSV's rate lives in its time column's spacing, which one row does not have.
  void warn_of_a_lost_rate(const Clip& clip) const {
    const double default_fps = PoseReadOptions{}.default_fps;
    if (clip.frame_count() != 1 || clip.rate == FrameRate::per_second(default_fps)) return;
    options_.warnings(options_.poses_path + ": a pose CSV of one frame holds no frame rate (this clip's is " +
                      format_number(clip.rate.fps()) + " fps); it reads back at " + format_number(default_fps) +
                      " fps unless " + option_ref("fps") + " says otherwise; a pose JSON keeps it");
  }

  const WriteOptions& options_;
};

}  // namespace

std::unique_ptr<ClipWriter> make_skeleton_json_writer(const WriteOptions& options) {
  return std::make_unique<SkeletonJsonOutput>(options);
}

}  // namespace posec
