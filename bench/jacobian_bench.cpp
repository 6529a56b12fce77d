// Analytic Jacobians per frame (bench/jacobian_vs_pinocchio.sh runs these beside Pinocchio):
//
//   BM_JacobianCompute_Small       JacobianWorkspace::compute on a generated 31-joint BVH (root with 6
//                                  channels, 30 joints with 3 rotations): every column's world field,
//                                  as Pinocchio's computeJointJacobians fills its 6 × nv matrix
//   BM_JacobianAllJoints_Small     compute, then every joint's 6 × N Jacobian (getJointJacobian for
//                                  each joint after computeJointJacobians)
//   BM_JacobianCompute_File, BM_JacobianAllJoints_File   the same on POSEC_BENCH_BVH's skeleton and
//                                  frames (31 joints for cmu_12_01_walk.bvh, plus its end sites)
//
// Counter ns_per_frame: wall time per frame.
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "posec/model/jacobian.hpp"

namespace {

using posec::bench::LoopClock;

void jacobian_benchmark(benchmark::State& state, const posec::BvhDocument& document, bool all_joints) {
  const posec::Skeleton& skeleton = document.skeleton;
  const std::size_t frames = document.clip.frame_count();
  posec::JacobianWorkspace workspace;
  workspace.compute(skeleton, document.clip.frame(0));
  std::vector<double> jacobian(6 * workspace.column_count());
  std::size_t frame = 0;
  const LoopClock clock;
  for (auto _ : state) {
    workspace.compute(skeleton, document.clip.frame(frame));
    if (all_joints) {
      for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
        workspace.joint_jacobian(j, {0.0, 0.0, 0.0}, jacobian);
        benchmark::DoNotOptimize(jacobian.data());
      }
    }
    benchmark::ClobberMemory();
    frame = frame + 1 == frames ? 0 : frame + 1;
  }
  state.counters["ns_per_frame"] = clock.ns_per(state, 1.0);
  state.counters["joints"] = static_cast<double>(skeleton.joint_count());
  state.counters["dofs"] = static_cast<double>(skeleton.dof_count());
}

const posec::BvhDocument& small_document() {
  static const posec::BvhDocument document =
      posec::bench::parse_bvh(posec::bench::make_small_bvh(31, 64), "jacobian31.bvh");
  return document;
}

void BM_JacobianCompute_Small(benchmark::State& state) { jacobian_benchmark(state, small_document(), false); }
void BM_JacobianAllJoints_Small(benchmark::State& state) { jacobian_benchmark(state, small_document(), true); }

void file_benchmark(benchmark::State& state, bool all_joints) {
  std::string error;
  const posec::BvhDocument* document = posec::bench::large_bvh_document(&error);
  if (document == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  jacobian_benchmark(state, *document, all_joints);
}
void BM_JacobianCompute_File(benchmark::State& state) { file_benchmark(state, false); }
void BM_JacobianAllJoints_File(benchmark::State& state) { file_benchmark(state, true); }

}  // namespace

BENCHMARK(BM_JacobianCompute_Small)->UseRealTime();
BENCHMARK(BM_JacobianAllJoints_Small)->UseRealTime();
BENCHMARK(BM_JacobianCompute_File)->UseRealTime();
BENCHMARK(BM_JacobianAllJoints_File)->UseRealTime();
