// Names to indices for `posec ik`, with an error for every name that is not there.
#include "pipeline/ik_problem.hpp"

#include <algorithm>
#include <stdexcept>

#include "base/suggest.hpp"

namespace posec {

namespace {

std::vector<std::string> joint_names(const Skeleton& skeleton) {
  std::vector<std::string> names;
  for (const Joint& joint : skeleton.joints()) names.push_back(joint.name);
  return names;
}

std::uint32_t joint_named(const Skeleton& skeleton, const std::string& name, const std::string& what) {
  if (const auto joint = skeleton.find_joint(name)) return *joint;
  throw InputError(in_options(what + " \"" + name + "\": no such joint in the skeleton" +
                              suggestion_suffix(name, joint_names(skeleton))));
}

// Which DoFs move: those of the `free` joints (all when none are named), less the `lock` joints'.
std::vector<std::uint8_t> movable_dofs(const Skeleton& skeleton, const IkRunOptions& options) {
  std::vector<std::uint8_t> movable(skeleton.dof_count(), options.free.empty() ? 1 : 0);
  auto mark = [&](const std::vector<std::string>& joints, const char* option, std::uint8_t value) {
    for (const std::string& name : joints) {
      const Joint& joint = skeleton.joints()[joint_named(skeleton, name, option_ref(option))];
      std::fill_n(movable.begin() + joint.first_dof, joint.dof_count, value);
    }
  };
  mark(options.free, "free", 1);
  mark(options.lock, "lock", 0);
  return movable;
}

}  // namespace

IkProblem resolve_ik_problem(const Skeleton& skeleton, const IkTargetSource& source, const IkRunOptions& options) {
  IkProblem problem;
  problem.skeleton = skeleton;
  problem.source = source.source();
  const std::vector<IkTargetEffector>& effectors = source.effectors();
  problem.target_effectors = effectors.size();
  problem.settings = options.settings;
  problem.settings.movable = movable_dofs(skeleton, options);
  std::vector<std::string> target_joints;
  for (const IkTargetEffector& effector : effectors) target_joints.push_back(effector.joint);
  for (const std::string& name : options.effectors) {
    if (std::find(target_joints.begin(), target_joints.end(), name) == target_joints.end()) {
      throw InputError(in_options(option_ref("effectors") + " \"" + name + "\": " + problem.source + " has no targets for it" +
                                  suggestion_suffix(name, target_joints)));
    }
  }
  for (std::size_t t = 0; t < effectors.size(); ++t) {
    const IkTargetEffector& effector = effectors[t];
    if (!options.effectors.empty() &&
        std::find(options.effectors.begin(), options.effectors.end(), effector.joint) == options.effectors.end()) {
      continue;
    }
    const auto joint = skeleton.find_joint(effector.joint);
    if (!joint) {
      const std::string message = "joint \"" + effector.joint + "\": no such joint in the skeleton" +
                                  suggestion_suffix(effector.joint, joint_names(skeleton));
      // A CSV effector's place is "FILE:LINE"; a JSON one's a pointer.
      throw InputError(effector.where.starts_with("/") ? at_pointer(problem.source, effector.where + "/joint", message)
                                                       : in_file(effector.where, message));
    }
    IkEffector settings = effector.settings;
    settings.joint = *joint;
    problem.used.push_back(t);
    problem.effectors.push_back(settings);
    problem.names.push_back(effector.joint);
  }
  // Two-bone chains: from the JSON targets, and from the options (their tip must be an effector).
  std::vector<TwoBoneRequest> requests = options.two_bone;
  for (std::size_t e = 0; e < problem.used.size(); ++e) {
    const IkTargetEffector& effector = effectors[problem.used[e]];
    if (effector.two_bone) requests.push_back({effector.two_bone->root, effector.two_bone->mid, effector.joint, effector.two_bone->pole});
  }
  std::vector<std::uint8_t> is_tip(problem.effectors.size(), 0);
  for (const TwoBoneRequest& request : requests) {
    IkChain chain;
    chain.joints.root = joint_named(skeleton, request.root, option_ref("two_bone"));
    chain.joints.mid = joint_named(skeleton, request.mid, option_ref("two_bone"));
    chain.joints.tip = joint_named(skeleton, request.tip, option_ref("two_bone"));
    const auto tip = std::find(problem.names.begin(), problem.names.end(), request.tip);
    if (tip == problem.names.end() || !problem.effectors[static_cast<std::size_t>(tip - problem.names.begin())].position) {
      throw InputError(in_options(option_ref("two_bone") + " " + request.root + "," + request.mid + "," + request.tip +
                                  ": the targets give no position for \"" + request.tip + "\""));
    }
    chain.effector = static_cast<std::size_t>(tip - problem.names.begin());
    chain.joints.tip_point = problem.effectors[chain.effector].point;
    chain.pole = request.pole;
    if (is_tip[chain.effector] != 0) {
      throw InputError(in_options(option_ref("two_bone") + ": \"" + request.tip + "\" ends two chains"));
    }
    is_tip[chain.effector] = 1;
    try {
      (void)TwoBoneSolver(skeleton, chain.joints, 1.0, true);
    } catch (const std::invalid_argument& e) {
      throw InputError(in_options(option_ref("two_bone") + " " + request.root + "," + request.mid + "," + request.tip + ": " + e.what()));
    }
    problem.chains.push_back(chain);
  }
  for (std::size_t e = 0; e < problem.effectors.size(); ++e) {
    if (is_tip[e] == 0) problem.numeric.push_back(e);
  }
  return problem;
}

}  // namespace posec
