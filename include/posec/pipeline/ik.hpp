// `posec ik` as a library call: a skeleton, targets per frame, and a clip of Φ that reaches them,
// written by any writer. The solved clip is a frame source (IK is a source of poses), pulled a
// block at a time like any reader's.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/formats/ik_targets.hpp"
#include "posec/model/ik.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec {

// Where each frame's solve starts.
enum class IkStart {
  Rest,    // the rest pose for the first frame, then the previous frame's solution
  Source,  // the skeleton input's own clip (or the pose file given), frame by frame
};

// A two-bone chain named on the command line: its tip is an effector of the targets.
struct TwoBoneRequest {
  std::string root, mid, tip;
  glm::dvec3 pole{0.0};
};

struct IkRunOptions {
  // The skeleton input and, with IkStart::Source, at most one pose file to start from (one frame:
  // the first frame's start; as many frames as the targets: each frame's); the read options, the
  // clip edits applied to the start, and where and how the solved clip is written.
  CompileOptions input;
  std::string targets_path;
  IkStart start = IkStart::Rest;
  std::vector<std::string> effectors;  // only these of the targets' joints; empty: all
  std::vector<std::string> free;       // only these joints' DoFs move; empty: all
  std::vector<std::string> lock;       // these joints' DoFs do not move
  std::vector<TwoBoneRequest> two_bone;
  IkSettings settings;
  std::string report_path;             // per frame and effector: residuals, iterations (.csv or .json)
};

// What a run reached: every (frame, effector) pair that missed its tolerance counted, the worst.
struct IkSummary {
  std::size_t frames = 0;
  std::size_t missed = 0;          // (frame, effector) pairs not reached
  std::size_t frames_missed = 0;   // frames with at least one
  std::size_t frames_without_targets = 0;
  double worst_position = 0.0;     // the length unit
  double worst_orientation = 0.0;  // radians
  std::size_t worst_frame = 0;
  std::string worst_joint;
  double characteristic_length = 0.0;
  [[nodiscard]] bool reached() const { return missed == 0; }
};

// Solves and writes the clip, or writes nothing and throws InputError (unknown joints with a
// suggestion, bad targets, times that disagree with the start clip's). Warnings (frames without
// targets) go to options.input.read.warnings.
[[nodiscard]] IkSummary solve_ik(const IkRunOptions& options);

}  // namespace posec
