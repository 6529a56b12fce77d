// `posec jacobian` as a library call: a skeleton and its clip (or its rest pose), one joint's
// Jacobian at a point of its frame for every frame, as Jacobian CSV (formats/jacobian_csv.hpp).
#pragma once

#include <string>

#include <glm/vec3.hpp>

#include "posec/model/jacobian.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec {

struct JacobianRunOptions {
  // The skeleton input, at most one pose file, how they are read and the clip edits (a frame
  // range, joint edits, limits); its write options are not used.
  CompileOptions input;
  std::string joint;          // a joint of the skeleton as edited
  glm::dvec3 point{0.0};      // in the joint's frame, in the skeleton's length unit
  JacobianOptions jacobian;
  std::string output_path = "-";
  int precision = 0;          // significant digits; 0: the shortest text that reads back exactly
};

// Writes the Jacobian CSV, or nothing: throws InputError for an unknown joint (with a suggestion),
// several clips, or a frame where the Jacobian is not defined (with where the frame is).
void write_jacobian(const JacobianRunOptions& options);

}  // namespace posec
