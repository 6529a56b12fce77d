// Shared glue of the libFuzzer targets in tests/fuzz: what counts as an expected outcome (success, or
// posec::InputError) and the checks made on what a reader returns. Anything else that escapes a
// target (another exception type, a sanitizer report, an abort from a check below, a timeout, memory
// over -rss_limit_mb) is a finding.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec_fuzz {

// A broken promise: "CHECK FAILED [label]" is what tools/fuzz.sh names the finding after.
[[noreturn]] inline void check_failed(const char* label, const char* what, const char* file, int line) {
  std::fprintf(stderr, "==posec-fuzz== CHECK FAILED [%s] at %s:%d: %s\n", label, file, line, what);
  std::fflush(stderr);
  std::abort();
}

#define POSEC_FUZZ_CHECK(label, condition)                  \
  ((condition) ? static_cast<void>(0)                       \
               : ::posec_fuzz::check_failed(label, #condition, __FILE__, __LINE__))

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Warnings go nowhere, but every one is read through, so that a dangling or garbled message shows
// under ASan here rather than in the CLI.
struct WarningCounter {
  std::size_t count = 0;
  std::size_t bytes = 0;
  static void sink(void* context, const std::string& message) {
    auto* self = static_cast<WarningCounter*>(context);
    ++self->count;
    for (char c : message) self->bytes += static_cast<unsigned char>(c);
  }
  [[nodiscard]] posec::Warnings warnings() { return {&WarningCounter::sink, this}; }
};

// The expected failure: an InputError that says what and where (error.hpp: at least one diagnostic).
inline void check_input_error(const posec::InputError& error) {
  POSEC_FUZZ_CHECK("error-without-diagnostic", !error.diagnostics().empty());
  for (const posec::Diagnostic& d : error.diagnostics()) {
    POSEC_FUZZ_CHECK("empty-diagnostic", !d.to_string().empty());
  }
  POSEC_FUZZ_CHECK("error-without-message", error.what() != nullptr);
}

// Runs `read`; success and InputError are the expected outcomes, anything else propagates to
// libFuzzer, which reports it as a crash (an uncaught exception ends in std::terminate).
template <class Read>
void expect_success_or_input_error(Read&& read) {
  try {
    read();
  } catch (const posec::InputError& error) {
    check_input_error(error);
  }
}

// What every reader promises of a skeleton it returns.
inline void check_skeleton(const posec::Skeleton& skeleton) {
  POSEC_FUZZ_CHECK("skeleton-no-joints", skeleton.joint_count() > 0);
  std::size_t dofs = 0;
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    const posec::Joint& joint = skeleton.joints()[j];
    POSEC_FUZZ_CHECK("skeleton-parent-order", joint.parent >= -1 && joint.parent < static_cast<std::int32_t>(j));
    POSEC_FUZZ_CHECK("skeleton-dof-layout", joint.first_dof == dofs);
    dofs += joint.dof_count;
    POSEC_FUZZ_CHECK("skeleton-channel-range", static_cast<std::size_t>(joint.first_channel) + joint.channel_count <=
                     skeleton.channels().size());
  }
  POSEC_FUZZ_CHECK("skeleton-dof-count", dofs == skeleton.dof_count());
  for (std::uint32_t q : skeleton.quaternion_dofs()) {
    POSEC_FUZZ_CHECK("skeleton-quaternion-range", static_cast<std::size_t>(q) + 4 <= skeleton.dof_count());
  }
  const std::vector<double> rest = skeleton.rest_pose();
  POSEC_FUZZ_CHECK("skeleton-rest-size", rest.size() == skeleton.dof_count());
}

// What every reader promises of a clip it returns for a skeleton, and one pass of FK over its first
// and last frames (what every command does next with it).
inline void check_clip(const posec::Skeleton& skeleton, const posec::Clip& clip) {
  POSEC_FUZZ_CHECK("clip-dof-count", clip.dof_count == skeleton.dof_count());
  POSEC_FUZZ_CHECK("clip-size", clip.values.size() == clip.frames * clip.dof_count);
  POSEC_FUZZ_CHECK("clip-fps", std::isfinite(clip.rate.fps()) && clip.rate.fps() > 0.0);
  for (double v : clip.values) POSEC_FUZZ_CHECK("clip-value-not-finite", std::isfinite(v));
  std::vector<posec::Affine> world(skeleton.joint_count());
  posec::evaluate_pose(skeleton, skeleton.rest_pose(), world);
  if (clip.frames > 0) {
    posec::evaluate_pose(skeleton, clip.frame(0), world);
    posec::evaluate_pose(skeleton, clip.frame(clip.frames - 1), world);
  }
}

}  // namespace posec_fuzz
