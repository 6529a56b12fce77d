// libFuzzer target: posec::read_skeleton_json.
#include <cstddef>
#include <cstdint>

#include "fuzz_common.hpp"
#include "posec/formats/skeleton_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = posec_fuzz::as_text(data, size);
  posec_fuzz::expect_success_or_input_error([&] {
    const posec::Skeleton skeleton = posec::read_skeleton_json(text, "fuzz.skeleton.json");
    posec_fuzz::check_skeleton(skeleton);
    posec::Clip rest;
    rest.dof_count = skeleton.dof_count();
    rest.append_frame(skeleton.rest_pose());
    posec_fuzz::check_clip(skeleton, rest);
  });
  return 0;
}
