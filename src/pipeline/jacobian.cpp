// One joint's Jacobian for every frame of a clip, pulled from its frame source piece by piece, so
// that memory stays flat however long the clip is.
#include "posec/pipeline/jacobian.hpp"

#include <stdexcept>

#include "posec/formats/jacobian_csv.hpp"
#include "base/suggest.hpp"

namespace posec {

namespace {

std::uint32_t find_joint(const Skeleton& skeleton, const std::string& name) {
  if (const auto joint = skeleton.find_joint(name)) return *joint;
  std::vector<std::string> names;
  for (const Joint& joint : skeleton.joints()) names.push_back(joint.name);
  throw InputError(in_options(option_ref("joint") + " \"" + name + "\": no such joint in the skeleton" +
                              suggestion_suffix(name, names)));
}

// The Jacobian CSV as a clip writer, so that the pipeline holds and threads its clip by the rules
// every writer follows: it needs the rate first (a time on every row), not the whole clip.
class JacobianOutput final : public ClipWriter {
 public:
  JacobianOutput(const JacobianRunOptions& options, std::uint32_t joint) : options_(options), joint_(joint) {}

  [[nodiscard]] bool needs_whole_clips(const Skeleton&) const override { return false; }
  [[nodiscard]] bool needs_rate_first() const override { return true; }
  void set_threads(unsigned /*threads*/) override {}  // one pose after another

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    FrameSource& frames = *clips.front().frames;
    const JacobianColumns columns = jacobian_columns(skeleton, options_.jacobian);
    OutputFile out(options_.output_path);
    JacobianCsvWriter writer(out, columns.names, options_.precision);
    JacobianWorkspace workspace;
    std::vector<double> jacobian(6 * columns.names.size());
    FrameValues piece;
    const FrameRate rate = frames.rate();
    const std::size_t dofs = skeleton.dof_count();
    std::size_t frame = 0;
    while (const std::size_t count = frames.next(piece)) {
      for (std::size_t f = 0; f < count; ++f, ++frame) {
        const std::span<const double> phi(piece.data() + f * dofs, dofs);
        try {
          workspace.compute(skeleton, phi, options_.jacobian);
        } catch (const std::domain_error& e) {
          throw InputError(frames.locate(frame, "frame " + std::to_string(frame) + ": " + e.what()));
        }
        workspace.joint_jacobian(joint_, options_.point, jacobian);
        writer.write_frame(frame, rate.time(frame), jacobian);
      }
    }
    out.commit();
  }

 private:
  const JacobianRunOptions& options_;
  std::uint32_t joint_;
};

}  // namespace

void write_jacobian(const JacobianRunOptions& options) {
  if (options.input.pose_paths.size() > 1) {
    throw InputError(in_options("a Jacobian is written for one clip; " +
                                std::to_string(options.input.pose_paths.size()) + " pose files were given"));
  }
  OpenedClips run = open_clips(options.input, std::nullopt);
  // An unknown joint is refused before any frame is read.
  JacobianOutput output(options, find_joint(run.skeleton(), options.joint));
  WriteOptions write;
  write.output_path = options.output_path;
  write_clips(run, output, write);
}

}  // namespace posec
