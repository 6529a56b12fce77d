// The world CSV writer as a clip writer: frames pulled a block at a time through FK to the text, so
// memory stays the same for any clip length.
#include <algorithm>

#include "posec/formats/format_table.hpp"
#include "posec/formats/kinematics_csv.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/formats/world_csv.hpp"
#include "posec/model/fk.hpp"

namespace posec {

namespace {

// Frames evaluated per pass: enough to keep every core busy, small enough that memory does not
// grow with the clip.
constexpr std::size_t kBlockFrames = 2048;

class WorldCsvOutput final : public ClipWriter {
 public:
  explicit WorldCsvOutput(const WriteOptions& options) : options_(options) {}

  [[nodiscard]] bool needs_whole_clips(const Skeleton&) const override { return false; }
  [[nodiscard]] bool needs_rate_first() const override { return true; }  // a time on every row
  void set_threads(unsigned threads) override { threads_ = threads; }

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    if (!options_.csv.kinematics.quantities.empty()) {
      write_kinematics(skeleton, *clips.front().frames);
      return;
    }
    FrameSource& source = *clips.front().frames;
    OutputFile out(options_.output_path);
    WorldCsvOptions csv = options_.csv;
    csv.threads = threads_;  // the text is formatted on as many threads as FK runs on
    WorldCsvWriter writer(out, skeleton, source.rate(), csv);
    const std::size_t expected = source.expected_frames();
    Clip block;
    block.dof_count = skeleton.dof_count();
    const FkPlan& plan = skeleton.fk_plan();  // the skeleton's own; the scratch is kept between blocks
    FkWorkspace workspace;
    std::vector<Affine> world;
    std::size_t written = 0;
    const Clip* whole = clips.front().whole;
    while (true) {
      // A block as FK takes it: kBlockFrames at most, however the source cuts its pieces; a clip in
      // memory is read in place.
      const std::size_t count = whole != nullptr ? std::min(kBlockFrames, whole->frame_count() - written)
                                                 : fill(source, block);
      if (count == 0) break;
      world.resize(count * skeleton.joint_count());
      if (whole != nullptr) {
        evaluate_clip(plan, *whole, written, count, world, workspace, threads_);
      } else {
        evaluate_clip(plan, block, 0, count, world, workspace, threads_);
      }
      writer.write_frames(written, count, world);
      written += count;
      if (options_.progress) options_.progress(written, std::max(written, expected));
    }
    writer.finish();
    out.commit();
  }

  // Quantities: frames through FK a block at a time, then through the kinematics stream, which holds
  // the few neighbours its derivatives read.
  void write_kinematics(const Skeleton& skeleton, FrameSource& source) {
    OutputFile out(options_.output_path);
    const KinematicsOptions& kinematics = options_.csv.kinematics;
    std::vector<std::string> names;
    std::vector<std::int32_t> parents;
    for (const Joint& joint : skeleton.joints()) {
      names.push_back(joint.name);
      parents.push_back(joint.parent);
    }
    KinematicsStream stream(names, parents, kinematics);
    KinematicsCsvWriter writer(out, skeleton, kinematics, options_.csv.precision);
    const FrameRate rate = source.rate();
    Clip block;
    block.dof_count = skeleton.dof_count();
    FkWorkspace workspace;
    std::vector<Affine> world;
    std::vector<JointKinematics> joints;
    std::size_t frame = 0;
    double time = 0.0;
    const std::size_t n = skeleton.joint_count();
    auto drain = [&] {
      while (stream.pop(frame, time, joints)) writer.write_frame(frame, time, joints);
    };
    std::size_t pushed = 0;
    try {
      while (const std::size_t count = fill(source, block)) {
        world.resize(count * n);
        evaluate_clip(skeleton.fk_plan(), block, 0, count, world, workspace, threads_);
        for (std::size_t f = 0; f < count; ++f, ++pushed) {
          stream.push(rate.time(pushed), std::span<const Affine>(world).subspan(f * n, n));
          drain();
        }
      }
      stream.finish();
    } catch (const KinematicsError& e) {
      throw InputError(source.locate(e.frame, e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(in_options(e.what()));
    }
    drain();
    if (stream.pushed() == 1 && needs_derivatives(kinematics)) {
      options_.warnings("the clip has one frame: its velocities and accelerations are written as 0");
    }
    out.commit();
  }

 private:
  // Up to kBlockFrames frames from the source into `block`; the source's pieces carried over.
  std::size_t fill(FrameSource& source, Clip& block) {
    const std::size_t dofs = block.dof_count;
    block.values.clear();
    block.frames = 0;
    while (block.frames < kBlockFrames) {
      if (carried_offset_ == carried_count_) {
        carried_offset_ = 0;
        carried_count_ = ended_ ? 0 : source.next(carried_);
        if (carried_count_ == 0) {
          ended_ = true;
          break;
        }
      }
      const std::size_t take = std::min(kBlockFrames - block.frames, carried_count_ - carried_offset_);
      if (block.frames == 0 && carried_offset_ == 0 && take == carried_count_) {
        // A whole piece that fits is the block itself: swapped, not copied.
        std::swap(block.values, carried_);
        block.values.resize(take * dofs);  // a source's piece may be longer than its frames
        block.frames = take;
        carried_offset_ = carried_count_;
        continue;
      }
      const auto first = carried_.begin() + static_cast<std::ptrdiff_t>(carried_offset_ * dofs);
      block.values.insert(block.values.end(), first, first + static_cast<std::ptrdiff_t>(take * dofs));
      block.frames += take;
      carried_offset_ += take;
    }
    return block.frames;
  }

  const WriteOptions& options_;
  unsigned threads_ = 0;
  FrameValues carried_;
  std::size_t carried_count_ = 0;
  std::size_t carried_offset_ = 0;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<ClipWriter> make_world_csv_writer(const WriteOptions& options) {
  return std::make_unique<WorldCsvOutput>(options);
}

}  // namespace posec
