// libFuzzer target: posec::read_pose_csv against several skeletons, and check_pose_structure; and
// its rows parsed in chunks of a few lines on three threads against one.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_pose_common.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)posec_fuzz::pose_skeletons();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = posec_fuzz::as_text(data, size);
  posec_fuzz::fuzz_pose(posec::PoseFormat::Csv, text, "fuzz.pose.csv",
                        [](auto&&... args) { return posec::read_pose_csv(args...); });
  // The same values and frame rate, or the same error, on three threads as on one.
  posec_fuzz::WarningCounter counter;
  const posec::Skeleton& skeleton = posec_fuzz::pose_skeletons().front().skeleton;
  const auto outcome = [&](unsigned threads) {
    posec::PoseReadOptions options;
    options.threads = threads;
    options.chunk_bytes = threads > 1 ? 48 : 0;
    std::pair<std::string, posec::FrameValues> result;
    try {
      const posec::Clip clip = posec::read_pose_csv(text, "fuzz.pose.csv", skeleton, options, counter.warnings());
      result.second = clip.values;
      result.second.push_back(clip.rate.fps());
    } catch (const posec::InputError& error) {
      for (const posec::Diagnostic& d : error.diagnostics()) result.first += d.to_string() + "\n";
    }
    return result;
  };
  POSEC_FUZZ_CHECK("pose-csv-parallel-differs", outcome(1) == outcome(3));
  return 0;
}
