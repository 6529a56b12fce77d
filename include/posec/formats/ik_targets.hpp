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
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"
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

// A whole target file in memory (what JSON targets are read as).
struct IkTargets {
  std::string source;  // the file's name, for messages
  std::vector<IkTargetEffector> effectors;
  std::size_t frames = 0;
  // The rate the file gives (a CSV's times, a JSON "fps"), if any.
  std::optional<FrameRate> rate;
  // frames × effectors, frame-major; an inactive goal is a frame without that effector's target.
  std::vector<IkGoal> goals;
  // Per frame, the line its targets start on (CSV; 0 for JSON), for messages.
  std::vector<std::size_t> lines;
  std::size_t frames_without_targets = 0;  // frames none of whose effectors has a target
};

// A target file read a block of frames at a time, so that a long clip's targets are never all in
// memory: a CSV is parsed as it is pulled (its effectors are the joints of its first frame, its rate
// that of its first two frames); JSON is read whole.
class IkTargetSource {
 public:
  virtual ~IkTargetSource() = default;
  [[nodiscard]] virtual const std::string& source() const = 0;
  [[nodiscard]] virtual const std::vector<IkTargetEffector>& effectors() const = 0;
  // The rate the file gives, if any (none for one frame, or JSON without "fps"), and the line
  // that gives it (a CSV's second frame; 0 for JSON).
  [[nodiscard]] virtual std::optional<FrameRate> rate() const = 0;
  [[nodiscard]] virtual std::size_t rate_line() const { return 0; }
  // The frame count, when known before the end.
  [[nodiscard]] virtual std::optional<std::size_t> frame_count() const = 0;
  // Replaces goals with the next frames' (up to `max`; count × effectors, frame-major) and lines
  // with the line each starts on (0: none, or JSON); returns the count, 0 at the end. Throws
  // InputError where the file turns out bad.
  virtual std::size_t next(std::size_t max, std::vector<IkGoal>& goals, std::vector<std::size_t>& lines) = 0;
  // An error at a line of the file (0: the file as a whole).
  [[nodiscard]] Diagnostic at_line(std::size_t line, std::string message) const;
};

// Opens either form, told apart by the first character that is not white space ('{': JSON); the
// stream must outlive the source. Throws InputError for anything it cannot take as it is: NaN or
// Inf, zero quaternions, weights or tolerances ≤ 0, frames out of order, times that are not one
// rate, unknown fields.
[[nodiscard]] std::unique_ptr<IkTargetSource> open_ik_targets(InputStream& input);
// The same over a text held whole.
[[nodiscard]] std::unique_ptr<IkTargetSource> open_ik_targets(std::string_view text, const std::string& source);
// Every frame of a target file, in memory.
[[nodiscard]] IkTargets read_ik_targets(std::string_view text, const std::string& source);
[[nodiscard]] IkTargets read_ik_targets_json(std::string_view text, const std::string& source);

}  // namespace posec
