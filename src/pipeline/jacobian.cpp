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

}  // namespace

void write_jacobian(const JacobianRunOptions& options) {
  if (options.input.pose_paths.size() > 1) {
    throw InputError(in_options("a Jacobian is written for one clip; " +
                                std::to_string(options.input.pose_paths.size()) + " pose files were given"));
  }
  OpenedClips run = open_clips(options.input, std::nullopt);
  FrameSource& source = *run.clips.front();
  const Skeleton& skeleton = source.skeleton();
  const std::uint32_t joint = find_joint(skeleton, options.joint);
  // A clip whose rate is known only at its end (a pose CSV's time column) is read whole first, so
  // that every row has its time.
  std::unique_ptr<FrameSource> held;
  FrameSource* frames = &source;
  if (!source.rate_final()) {
    held = std::make_unique<HeldClip>(skeleton, read_whole(source));
    frames = held.get();
  }

  const JacobianColumns columns = jacobian_columns(skeleton, options.jacobian);
  OutputFile out(options.output_path);
  JacobianCsvWriter writer(out, columns.names, options.precision);
  JacobianWorkspace workspace;
  std::vector<double> jacobian(6 * columns.names.size());
  std::vector<double> piece;
  const FrameRate rate = frames->rate();
  const std::size_t dofs = skeleton.dof_count();
  std::size_t frame = 0;
  while (const std::size_t count = frames->next(piece)) {
    for (std::size_t f = 0; f < count; ++f, ++frame) {
      const std::span<const double> phi(piece.data() + f * dofs, dofs);
      try {
        workspace.compute(skeleton, phi, options.jacobian);
      } catch (const std::domain_error& e) {
        throw InputError(frames->locate(frame, "frame " + std::to_string(frame) + ": " + e.what()));
      }
      workspace.joint_jacobian(joint, options.point, jacobian);
      writer.write_frame(frame, rate.time(frame), jacobian);
    }
  }
  out.commit();
}

}  // namespace posec
