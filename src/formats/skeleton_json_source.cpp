// A posec skeleton as an input: the skeleton, and its rest pose as a clip of one frame.
#include "posec/formats/format_table.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

OpenedInput open_skeleton_json_input(InputStream& input, std::string head, const ReadOptions& options) {
  input.read_rest(head);
  Skeleton skeleton = read_skeleton_json(head, input.display_name());
  Clip rest;
  rest.dof_count = skeleton.dof_count();
  rest.rate = FrameRate::per_second(options.pose.default_fps);
  rest.append_frame(skeleton.rest_pose());
  OpenedInput opened;
  opened.clip_name = "rest";
  opened.rest_pose = true;
  opened.files_read.push_back(input.path());
  opened.frames = std::make_unique<HeldClip>(std::move(skeleton), std::move(rest));
  return opened;
}

}  // namespace posec

namespace posec {

void check_skeleton_json_file(InputStream& input, std::string head, const CheckOptions& /*options*/) {
  input.read_rest(head);
  (void)read_skeleton_json(head, input.display_name());
}

}  // namespace posec
