// IK target files: where effectors are to be, frame by frame (docs/formats.md).
//
// Two forms. A world CSV as posec writes it (`frame,time,joint,x,y,z` gives position targets; the
// matrices form gives position and orientation targets), so that the output of `posec compile
// --csv positions`, or a pose estimator's joint positions in that layout, is a target file as it
// is. Or posec JSON (`"format": "posec-ik-targets"`, schemas/posec-ik-targets.schema.json): per
// effector a joint, a point in its frame, positions and/or orientations per frame, weights,
// tolerances, and optionally a two-bone chain it ends.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/base/error.hpp"
#include "posec/model/clip.hpp"
#include "posec/model/ik.hpp"

namespace posec {

// A two-bone chain ROOT → MID → the effector's joint, solved in closed form (two_bone_ik.hpp); the
// pole, in world space, says which way the middle joint bends.
struct TwoBoneChain {
  std::string root;
  std::string mid;
  glm::dvec3 pole{0.0};
};

// An effector as a target file names it: by joint name, its solver settings (the joint index is
// the caller's to find, in its skeleton).
struct IkTargetEffector {
  std::string joint;
  IkEffector settings;
  std::optional<TwoBoneChain> two_bone;
  std::string where;  // where the file declares it (a JSON pointer, a CSV line), for messages
};

struct IkTargets {
  std::string source;  // the file's name, for messages
  std::vector<IkTargetEffector> effectors;
  std::size_t frames = 0;
  // The rate the file gives (a CSV's times, a JSON "fps"), if any.
  std::optional<FrameRate> rate;
  // frames × effectors, frame-major; an inactive goal is a frame without that effector's target.
  std::vector<IkGoal> goals;
  // Per frame, where its targets start (line numbers for CSV; 0 for JSON), for messages.
  std::vector<std::size_t> lines;
  std::size_t frames_without_targets = 0;  // frames none of whose effectors has a target

  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const;
};

// Reads either form, told apart by the first character that is not white space ('{': JSON).
// Throws InputError for anything it cannot take as it is: NaN or Inf, zero quaternions, weights
// or tolerances ≤ 0, frames out of order, times that are not one rate, unknown fields.
[[nodiscard]] IkTargets read_ik_targets(std::string_view text, const std::string& source);
[[nodiscard]] IkTargets read_ik_targets_csv(std::string_view text, const std::string& source);
[[nodiscard]] IkTargets read_ik_targets_json(std::string_view text, const std::string& source);

}  // namespace posec
