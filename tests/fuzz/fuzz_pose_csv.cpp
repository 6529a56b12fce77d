// libFuzzer target: posec::read_pose_csv against several skeletons, and check_pose_structure.
#include <cstddef>
#include <cstdint>

#include "fuzz_pose_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)posec_fuzz::pose_skeletons();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  posec_fuzz::fuzz_pose(posec::PoseFormat::Csv, posec_fuzz::as_text(data, size), "fuzz.pose.csv",
                        [](auto&&... args) { return posec::read_pose_csv(args...); });
  return 0;
}
