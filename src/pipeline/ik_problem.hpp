// What `posec ik` solves, resolved against the skeleton: effectors by joint index, which DoFs
// move, the two-bone chains, and each frame's goals (pipeline/ik.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "posec/formats/ik_targets.hpp"
#include "posec/model/ik.hpp"
#include "posec/model/two_bone_ik.hpp"
#include "posec/pipeline/ik.hpp"

namespace posec {

struct IkChain {
  TwoBoneJoints joints;
  glm::dvec3 pole{0.0};
  std::size_t effector = 0;  // the tip's, in IkProblem::effectors
};

struct IkProblem {
  Skeleton skeleton;
  std::string source;                // the target file's name
  std::size_t target_effectors = 0;  // how many effectors the file has
  // The targets' effectors used (their indices among the file's) and, for each, its solver
  // settings with the joint found.
  std::vector<std::size_t> used;
  std::vector<IkEffector> effectors;
  std::vector<std::string> names;  // each used effector's joint name
  // The effectors the numeric solver takes (those not the tip of a two-bone chain), as indices
  // into effectors.
  std::vector<std::size_t> numeric;
  std::vector<IkChain> chains;
  IkSettings settings;
};

// Finds every name in the skeleton (unknown ones are an error with a suggestion) and checks what
// the options ask for against the targets.
[[nodiscard]] IkProblem resolve_ik_problem(const Skeleton& skeleton, const IkTargetSource& targets, const IkRunOptions& options);

}  // namespace posec
