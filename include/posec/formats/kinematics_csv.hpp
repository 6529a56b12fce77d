// The world CSV with kinematic quantities (`--csv positions,quaternions,velocity,…`): a header
// `frame,time,joint,` then each quantity's columns in the order asked for; one row per frame and
// joint. See docs/formats.md.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "posec/formats/output_file.hpp"
#include "posec/model/kinematics.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

class KinematicsCsvWriter {
 public:
  // Writes the header (after a comment line saying what smoothing was applied, when some was).
  KinematicsCsvWriter(OutputFile& out, const Skeleton& skeleton, const KinematicsOptions& options, int precision);
  void write_frame(std::size_t frame, double time, std::span<const JointKinematics> joints);

 private:
  OutputFile& out_;
  KinematicsOptions options_;
  int precision_;
  double rate_factor_;  // radians to the angular rate unit
  std::vector<std::string> names_;
  std::vector<std::array<double, 3>> previous_euler_;  // per quantity and joint: curves without jumps
  bool first_frame_ = true;
  std::string text_;
};

}  // namespace posec
