// posec_ik_bench: the posec side of bench/ik_vs_peers.sh, a plain executable (not Google
// Benchmark) because the figures wanted are distributions of single solves and whole-clip rates,
// and the peers (bench/peers/ikpy_arm.py, pinocchio_clik.py) must read the very same inputs.
//
//   posec_ik_bench targets SKELETON EFFECTOR COUNT SEED OUT.csv
//       COUNT random poses, each DoF uniform within its limits (splitmix64, so the file is the same
//       on every machine), and EFFECTOR's world position for each; a first row "rest" holds the
//       rest pose. Columns: index, the DoFs by full name, x, y, z.
//   posec_ik_bench arm SKELETON EFFECTOR TARGETS.csv OUT.csv [TOLERANCE|default]
//       Each target solved from the rest pose, position only, one solver reused; every solve timed
//       alone. OUT: index, time_ns, iterations, converged, error (evaluate_pose's), the DoFs.
//   posec_ik_bench clip SKELETON TARGETS [JOINT,JOINT,…] [REPEATS]
//       The targets' frames (a world CSV or posec-ik-targets JSON) solved in order, each from the
//       solution before (the first from the rest pose), on this thread; the whole pass timed
//       REPEATS times (default 5), the median kept.
// Results go to stdout as `key value` lines for the script.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "posec/formats/ik_targets.hpp"
#include "posec/formats/input.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/ik.hpp"
#include "posec/pipeline/compile.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// splitmix64 rather than <random>'s distributions, whose output the standard leaves to each library.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

std::uint32_t joint_of(const posec::Skeleton& skeleton, const std::string& name) {
  if (const auto joint = skeleton.find_joint(name)) return *joint;
  throw std::runtime_error("no joint \"" + name + "\" in the skeleton");
}

glm::dvec3 world_position(const posec::Skeleton& skeleton, std::span<const double> phi, std::uint32_t joint,
                          std::vector<posec::Affine>& world) {
  posec::evaluate_pose(skeleton, phi, world);
  return {world[joint](0, 3), world[joint](1, 3), world[joint](2, 3)};
}

bool within_limits(const posec::Skeleton& skeleton, std::span<const double> phi) {
  for (std::size_t d = 0; d < phi.size(); ++d) {
    const auto& limits = skeleton.dofs()[d].limits;
    if (limits && (phi[d] < limits->min || phi[d] > limits->max)) return false;
  }
  return true;
}

void write_row(std::FILE* out, const std::string& index, std::span<const double> phi, const glm::dvec3& p) {
  std::fprintf(out, "%s", index.c_str());
  for (const double v : phi) std::fprintf(out, ",%.17g", v);
  std::fprintf(out, ",%.17g,%.17g,%.17g\n", p.x, p.y, p.z);
}

int make_targets(const posec::Skeleton& skeleton, std::uint32_t effector, std::size_t count, std::uint64_t seed,
                 const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + path);
  std::fprintf(out, "index");
  for (const posec::Dof& dof : skeleton.dofs()) std::fprintf(out, ",%s", dof.full_name.c_str());
  std::fprintf(out, ",x,y,z\n");
  std::vector<posec::Affine> world(skeleton.joint_count());
  std::vector<double> phi = skeleton.rest_pose();
  write_row(out, "rest", phi, world_position(skeleton, phi, effector, world));
  SplitMix64 random{seed};
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t d = 0; d < phi.size(); ++d) {
      const auto& limits = skeleton.dofs()[d].limits;
      if (!limits) throw std::runtime_error(skeleton.dofs()[d].full_name + " has no limits to draw within");
      phi[d] = limits->min + (limits->max - limits->min) * random.uniform();
    }
    write_row(out, std::to_string(i), phi, world_position(skeleton, phi, effector, world));
  }
  return std::fclose(out) == 0 ? 0 : 1;
}

// The targets file as make_targets wrote it: rows of DoFs then x, y, z; the "rest" row first.
struct ArmTargets {
  std::vector<double> rest;
  std::vector<glm::dvec3> positions;
};

ArmTargets read_arm_targets(const std::string& path, std::size_t dofs) {
  const posec::TextInput input = posec::read_input(path);
  ArmTargets targets;
  std::size_t start = input.text.find('\n') + 1;  // past the header
  while (start < input.text.size()) {
    const std::size_t end = std::min(input.text.find('\n', start), input.text.size());
    const std::string line = input.text.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    std::vector<double> values;
    std::size_t at = line.find(',');
    while (at != std::string::npos) {
      values.push_back(std::stod(line.substr(at + 1)));
      at = line.find(',', at + 1);
    }
    if (values.size() != dofs + 3) {
      throw std::runtime_error(path + ": expected " + std::to_string(dofs + 3) + " values a row, got " +
                               std::to_string(values.size()));
    }
    if (line.starts_with("rest,")) {
      targets.rest.assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(dofs));
    } else {
      targets.positions.push_back({values[dofs], values[dofs + 1], values[dofs + 2]});
    }
  }
  if (targets.rest.size() != dofs) throw std::runtime_error(path + ": no \"rest\" row");
  return targets;
}

int solve_arm(const posec::Skeleton& skeleton, std::uint32_t effector, const std::string& targets_path,
              const std::string& out_path, const std::string& tolerance, int restarts) {
  const ArmTargets targets = read_arm_targets(targets_path, skeleton.dof_count());
  posec::IkSettings settings;
  if (tolerance != "default") settings.position_tolerance = std::stod(tolerance);
  settings.restarts = restarts;
  posec::IkEffector tool;
  tool.joint = effector;
  posec::IkSolver solver(skeleton, {tool}, settings);
  std::vector<posec::IkGoal> goals(1);
  std::vector<double> phi(skeleton.dof_count());
  std::vector<posec::Affine> world(skeleton.joint_count());
  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + out_path);
  std::fprintf(out, "index,time_ns,iterations,converged,error");
  for (const posec::Dof& dof : skeleton.dofs()) std::fprintf(out, ",%s", dof.full_name.c_str());
  std::fprintf(out, "\n");
  // An untimed pass over the first targets first, so that the first timed solves do not pay for
  // cold caches and a clock still ramping up.
  for (std::size_t i = 0; i < std::min<std::size_t>(1000, targets.positions.size()); ++i) {
    goals[0].position = targets.positions[i];
    std::copy(targets.rest.begin(), targets.rest.end(), phi.begin());
    (void)solver.solve(goals, phi);
  }
  for (std::size_t i = 0; i < targets.positions.size(); ++i) {
    goals[0].position = targets.positions[i];
    std::copy(targets.rest.begin(), targets.rest.end(), phi.begin());
    const Clock::time_point t0 = Clock::now();
    const posec::IkResult result = solver.solve(goals, phi, i);
    const Clock::time_point t1 = Clock::now();
    // The error from FK, not the solver's own residual: the check must not trust what it checks.
    const double error = glm::length(world_position(skeleton, phi, effector, world) - targets.positions[i]);
    std::fprintf(out, "%zu,%lld,%d,%d,%.17g", i,
                 static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count()),
                 result.iterations, result.converged ? 1 : 0, within_limits(skeleton, phi) ? error : INFINITY);
    for (const double v : phi) std::fprintf(out, ",%.17g", v);
    std::fprintf(out, "\n");
  }
  std::printf("tolerance %.17g\n", solver.position_tolerance(0));
  std::printf("solves %zu\n", targets.positions.size());
  return std::fclose(out) == 0 ? 0 : 1;
}

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    if (comma > start) names.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

int solve_clip(const posec::Skeleton& skeleton, const std::string& targets_path, const std::string& effector_list,
               int repeats) {
  const posec::TextInput input = posec::read_input(targets_path);
  const posec::IkTargets targets = posec::read_ik_targets(input.text, input.display_name);
  const std::vector<std::string> wanted = split(effector_list);
  std::vector<std::size_t> used;
  std::vector<posec::IkEffector> effectors;
  for (std::size_t t = 0; t < targets.effectors.size(); ++t) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), targets.effectors[t].joint) == wanted.end()) continue;
    posec::IkEffector effector = targets.effectors[t].settings;
    effector.joint = joint_of(skeleton, targets.effectors[t].joint);
    used.push_back(t);
    effectors.push_back(effector);
  }
  if (effectors.empty() || (!wanted.empty() && effectors.size() != wanted.size())) {
    throw std::runtime_error(targets_path + ": targets for " + std::to_string(effectors.size()) + " of the effectors asked");
  }
  // Goals gathered per frame before the clock starts: the reading is not what is measured.
  std::vector<posec::IkGoal> goals(targets.frames * used.size());
  for (std::size_t f = 0; f < targets.frames; ++f) {
    for (std::size_t e = 0; e < used.size(); ++e) goals[f * used.size() + e] = targets.goals[f * targets.effectors.size() + used[e]];
  }
  posec::IkSolver solver(skeleton, effectors);
  std::vector<double> start = skeleton.rest_pose();
  for (std::size_t d = 0; d < start.size(); ++d) {
    if (const auto& limits = skeleton.dofs()[d].limits) start[d] = std::clamp(start[d], limits->min, limits->max);
  }
  std::vector<double> phi(start.size());
  std::vector<double> seconds;
  std::size_t reached = 0, iterations = 0;
  double worst = 0.0;
  for (int r = 0; r < repeats; ++r) {
    std::copy(start.begin(), start.end(), phi.begin());
    reached = iterations = 0;
    worst = 0.0;
    const Clock::time_point t0 = Clock::now();
    for (std::size_t f = 0; f < targets.frames; ++f) {
      const posec::IkResult result = solver.solve(std::span(goals).subspan(f * used.size(), used.size()), phi);
      reached += result.converged ? 1 : 0;
      iterations += static_cast<std::size_t>(result.iterations);
      for (const posec::IkEffectorResult& e : result.effectors) worst = std::max(worst, e.position_error);
    }
    seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  std::printf("frames %zu\neffectors %zu\ndofs %zu\n", targets.frames, effectors.size(), skeleton.dof_count());
  std::printf("seconds %.6f\nframes_per_s %.1f\n", median, static_cast<double>(targets.frames) / median);
  std::printf("reached %zu\nmean_iterations %.2f\nworst_position_error %.3g\n", reached,
              static_cast<double>(iterations) / static_cast<double>(targets.frames), worst);
  std::printf("position_tolerance %.3g\n", solver.position_tolerance(0));
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: posec_ik_bench targets SKELETON EFFECTOR COUNT SEED OUT.csv\n"
               "       posec_ik_bench arm SKELETON EFFECTOR TARGETS.csv OUT.csv [TOLERANCE|default [RESTARTS]]\n"
               "       posec_ik_bench clip SKELETON TARGETS [JOINT,JOINT,...] [REPEATS]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() < 3) return usage();
  try {
    const posec::Skeleton skeleton = posec::load_skeleton(args[1]);
    if (args[0] == "targets" && args.size() == 6) {
      return make_targets(skeleton, joint_of(skeleton, args[2]), std::stoul(args[3]), std::stoull(args[4]), args[5]);
    }
    if (args[0] == "arm" && args.size() >= 5 && args.size() <= 7) {
      return solve_arm(skeleton, joint_of(skeleton, args[2]), args[3], args[4], args.size() >= 6 ? args[5] : "1e-6",
                       args.size() == 7 ? std::stoi(args[6]) : 0);
    }
    if (args[0] == "clip" && args.size() >= 3 && args.size() <= 5) {
      return solve_clip(skeleton, args[2], args.size() >= 4 ? args[3] : "", args.size() == 5 ? std::stoi(args[4]) : 5);
    }
    return usage();
  } catch (const std::exception& e) {  // InputError included: its what() is its diagnostics
    std::fprintf(stderr, "posec_ik_bench: %s\n", e.what());
  }
  return 2;
}
