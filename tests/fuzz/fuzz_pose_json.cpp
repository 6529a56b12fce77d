// libFuzzer target: posec::read_pose_json against several skeletons, and check_pose_structure.
#include <cstddef>
#include <cstdint>

#include "fuzz_pose_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)posec_fuzz::pose_skeletons();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  posec_fuzz::fuzz_pose(posec::PoseFormat::Json, posec_fuzz::as_text(data, size), "fuzz.pose.json",
                        [](auto&&... args) { return posec::read_pose_json(args...); });
  return 0;
}
