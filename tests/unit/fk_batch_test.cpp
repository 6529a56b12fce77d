// The batched FK path (evaluate_poses, evaluate_clip) against the scalar reference evaluate_pose:
// every joint type of samples/showcase, random and edge-case poses, partial batches, huge and
// non-finite angles, on every instruction set compiled in that this processor has (Highway's
// SetSupportedTargetsForTest), and the same bits whatever the thread count or batch position; and
// FkPlan with FkWorkspace against the calls on a Skeleton, bit for bit.
//
// Tolerance: the two paths compute the same product associated differently, with sines and
// cosines within 3 ulp, so entries agree to a few ulps of the matrix's scale (its largest entry, at
// least 1) times the depth of the chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <hwy/targets.h>

#include "model/simd_targets.hpp"
#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/model/fk.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/simd_test_support.hpp"
#include "unit/test_support.hpp"

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;
// Ulps of the matrix scale allowed per joint of depth.
constexpr double kUlpsPerLevel = 8.0;

const posec::Skeleton& showcase() {
  static const posec::Skeleton skeleton = posec::read_skeleton_json(
      posec::test::read_text(posec::test::source_dir() / "samples/showcase/showcase.skeleton.json"),
      "showcase.skeleton.json");
  return skeleton;
}

std::vector<int> depths(const posec::Skeleton& skeleton) {
  std::vector<int> depth(skeleton.joint_count(), 1);
  for (std::size_t j = 0; j < depth.size(); ++j) {
    const auto parent = skeleton.joints()[j].parent;
    if (parent >= 0) depth[j] = depth[static_cast<std::size_t>(parent)] + 1;
  }
  return depth;
}

class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}
  double next(double lo, double hi) {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state_ >> 11) / 9007199254740992.0;
    return lo + (hi - lo) * u;
  }

 private:
  std::uint64_t state_;
};

// Frames of Φ with every DoF in a plausible range for its kind; angles within ±angle_range.
posec::Clip random_clip(const posec::Skeleton& skeleton, std::size_t frames, std::uint64_t seed,
                        double angle_range = 4 * kPi) {
  posec::Clip clip;
  clip.dof_count = skeleton.dof_count();
  Lcg random(seed);
  const std::vector<double> rest = skeleton.rest_pose();
  for (std::size_t f = 0; f < frames; ++f) {
    auto row = clip.append_frame(rest);
    for (std::size_t d = 0; d < row.size(); ++d) {
      switch (skeleton.dofs()[d].kind) {
        case posec::DofKind::Angle: row[d] = random.next(-angle_range, angle_range); break;
        case posec::DofKind::Length: row[d] = random.next(-3.0, 3.0); break;
        case posec::DofKind::Scale: row[d] = random.next(0.1, 4.0); break;
        case posec::DofKind::Shear: row[d] = random.next(-1.5, 1.5); break;
        case posec::DofKind::QuaternionComponent: row[d] = random.next(-2.0, 2.0); break;
      }
    }
  }
  return clip;
}

struct Comparison {
  double worst_ulps = 0.0;  // of the matrix scale, divided by the joint's depth
  std::size_t mismatches = 0;
};

// Every frame of `world` (frames [first, first + count) of clip) against evaluate_pose.
Comparison compare_with_scalar(const posec::Skeleton& skeleton, const posec::Clip& clip,
                               std::size_t first, std::size_t count,
                               const std::vector<posec::Affine>& world) {
  Comparison result;
  const std::size_t joints = skeleton.joint_count();
  const std::vector<int> depth = depths(skeleton);
  std::vector<posec::Affine> expected(joints);
  for (std::size_t f = 0; f < count; ++f) {
    posec::evaluate_pose(skeleton, clip.frame(first + f), expected);
    for (std::size_t j = 0; j < joints; ++j) {
      const posec::Affine& e = expected[j];
      const posec::Affine& got = world[f * joints + j];
      double scale = 1.0;
      for (double v : e.m) scale = std::max(scale, std::fabs(v));
      const double tolerance = kUlpsPerLevel * depth[j] * kEps * scale;
      for (std::size_t i = 0; i < 12; ++i) {
        const bool both_nan = std::isnan(e.m[i]) && std::isnan(got.m[i]);
        const double diff = std::fabs(got.m[i] - e.m[i]);
        if (!both_nan && std::isfinite(e.m[i]) && std::isfinite(scale)) {
          result.worst_ulps = std::max(result.worst_ulps, diff / (kEps * scale) / depth[j]);
        }
        const bool ok = both_nan || got.m[i] == e.m[i] || diff <= tolerance;
        if (!ok && ++result.mismatches <= 10) {
          ADD_FAILURE() << std::setprecision(17) << "frame " << first + f << ", joint "
                        << skeleton.joints()[j].name << " (depth " << depth[j] << "), entry " << i
                        << ": batched " << got.m[i] << ", scalar " << e.m[i] << ", difference "
                        << diff << " > " << tolerance;
        }
      }
    }
  }
  return result;
}

std::vector<posec::Affine> batched(const posec::Skeleton& skeleton, const posec::Clip& clip,
                                   std::size_t first, std::size_t count) {
  std::vector<posec::Affine> world(count * skeleton.joint_count());
  posec::evaluate_poses(
      skeleton, std::span(clip.values.data() + first * clip.dof_count, count * clip.dof_count),
      world);
  return world;
}

// posec chooses the instruction set itself (not through libhwy, which costs 8 ms to load); on this
// processor it must find the same targets as libhwy's own detection, and choose the best of them.
TEST(SimdTargets, AgreeWithHighwaysDetection) {
  const std::int64_t x86 = (HWY_SSSE3 | HWY_SSE4 | HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL) & HWY_TARGETS;
  EXPECT_EQ(posec::simd::supported_targets() & x86, hwy::SupportedTargets() & x86)
      << "posec: " << std::hex << posec::simd::supported_targets() << ", Highway: " << hwy::SupportedTargets();
  std::vector<std::int64_t> expected;
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) expected.push_back(target);
  EXPECT_EQ(posec::simd::compiled_and_supported_targets(), expected);
  EXPECT_STREQ(posec::fk_simd_target(), hwy::TargetName(expected.front()));
}

TEST(FkBatch, ShowcaseHasEveryJointType) {
  std::vector<bool> seen(posec::joint_type_names().size(), false);
  for (const auto& spec : showcase().description().joints) seen[static_cast<std::size_t>(spec.type)] = true;
  for (std::size_t t = 0; t < seen.size(); ++t) {
    EXPECT_TRUE(seen[t]) << "samples/showcase lacks a " << posec::joint_type_names()[t] << " joint";
  }
}

TEST(FkBatch, ShowcaseRandomPosesMatchScalarOnEveryTarget) {
  const posec::Skeleton& skeleton = showcase();
  const posec::Clip clip = random_clip(skeleton, 203, 1);
  posec::test::for_each_simd_target([&] {
    const Comparison c = compare_with_scalar(skeleton, clip, 0, clip.frame_count(),
                                             batched(skeleton, clip, 0, clip.frame_count()));
    EXPECT_EQ(c.mismatches, 0U);
    RecordProperty(std::string("worst_ulps_") + posec::fk_simd_target(), std::to_string(c.worst_ulps));
    std::printf("  %-7s worst difference %.2f ulps of the matrix scale per level\n",
                posec::fk_simd_target(), c.worst_ulps);
  });
}

TEST(FkBatch, ShowcaseSweepClipMatchesScalar) {
  const posec::Skeleton& skeleton = showcase();
  const auto path = posec::test::source_dir() / "samples/showcase/sweep.pose.csv";
  const posec::Clip clip = posec::read_pose_csv(posec::test::read_text(path), "sweep.pose.csv",
                                                skeleton, posec::PoseReadOptions{}, posec::Warnings{});
  ASSERT_GT(clip.frame_count(), 0U);
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, clip.frame_count(),
                                  batched(skeleton, clip, 0, clip.frame_count()))
                  .mismatches,
              0U);
  });
}

TEST(FkBatch, RestPoseMatchesScalar) {
  const posec::Skeleton& skeleton = showcase();
  posec::Clip clip;
  clip.dof_count = skeleton.dof_count();
  for (int f = 0; f < 5; ++f) clip.append_frame(skeleton.rest_pose());
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, 5, batched(skeleton, clip, 0, 5)).mismatches, 0U);
  });
}

// Partial batches: any frame count, and a frame's bits do not depend on where its batch starts.
TEST(FkBatch, AnyFrameCountAndBatchPositionGiveTheSameBits) {
  const posec::Skeleton& skeleton = showcase();
  const std::size_t joints = skeleton.joint_count();
  const posec::Clip clip = random_clip(skeleton, 41, 2);
  posec::test::for_each_simd_target([&] {
    const std::vector<posec::Affine> all = batched(skeleton, clip, 0, 41);
    for (std::size_t first : {0U, 1U, 3U, 7U, 9U}) {
      for (std::size_t count : {1U, 2U, 3U, 5U, 7U, 8U, 9U, 15U, 16U, 17U, 31U}) {
        if (first + count > 41) continue;
        SCOPED_TRACE(::testing::Message() << "frames [" << first << ", " << first + count << ")");
        const std::vector<posec::Affine> part = batched(skeleton, clip, first, count);
        EXPECT_EQ(std::memcmp(part.data(), all.data() + first * joints, part.size() * sizeof(posec::Affine)), 0);
        EXPECT_EQ(compare_with_scalar(skeleton, clip, first, count, part).mismatches, 0U);
      }
    }
  });
}

TEST(FkBatch, ZeroFramesWritesNothing) {
  const posec::Skeleton& skeleton = showcase();
  std::vector<posec::Affine> none;
  posec::evaluate_poses(skeleton, {}, none);
  posec::Clip clip = random_clip(skeleton, 3, 3);
  posec::evaluate_clip(skeleton, clip, 1, 0, none, 2);
  SUCCEED();
}

// Angles at and beyond Highway's documented range (±39000), huge values, tiny ones, signed zeros
// and subnormals: the out-of-range lanes go through std::sin and std::cos, so they match exactly
// what the scalar path computes for them; mixed in batches with ordinary angles.
TEST(FkBatch, HugeAndTinyAnglesMatchScalar) {
  const posec::Skeleton& skeleton = showcase();
  const std::vector<double> specials = {
      0.0,     -0.0,    1e-300,  -5e-324, 1e-9,    kPi,     -kPi / 2, 38999.9, 39000.0,
      -39000.0, 39000.0000001, 1e5, -1e6,  1e9,     -3e15,   1e22,     1e300,   -1.7e308};
  posec::Clip clip = random_clip(skeleton, 64, 4);
  Lcg random(5);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    auto row = clip.frame(f);
    for (std::size_t d = 0; d < row.size(); ++d) {
      if (skeleton.dofs()[d].kind != posec::DofKind::Angle) continue;
      // Most angles special, some ordinary, so batches mix both.
      if (random.next(0, 1) < 0.7) {
        row[d] = specials[static_cast<std::size_t>(random.next(0, static_cast<double>(specials.size())))];
      }
    }
  }
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, clip.frame_count(),
                                  batched(skeleton, clip, 0, clip.frame_count()))
                  .mismatches,
              0U);
  });
}

// A hinge at exactly zero is the identity rotation, bit for bit, as in the scalar path.
TEST(FkBatch, ZeroAngleIsExactlyIdentity) {
  const posec::Skeleton skeleton = posec::read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"}, "joints": [
           {"name": "a", "type": "ball", "rotation": "zxy", "offset": [0, 0, 0]}]})",
      "zero.skeleton.json");
  posec::Clip clip;
  clip.dof_count = skeleton.dof_count();
  clip.append_frame(std::vector<double>{0.0, -0.0, 0.0});
  posec::test::for_each_simd_target([&] {
    const auto world = batched(skeleton, clip, 0, 1);
    const posec::Affine identity;
    EXPECT_EQ(std::memcmp(world[0].m, identity.m, sizeof identity.m), 0);
  });
}

// NaN and infinite angles give NaN where the scalar path does, and leave other frames alone.
TEST(FkBatch, NonFiniteAnglesStayInTheirFrame) {
  const posec::Skeleton& skeleton = showcase();
  posec::Clip clip = random_clip(skeleton, 19, 6);
  for (std::size_t f : {2U, 11U}) {
    auto row = clip.frame(f);
    for (std::size_t d = 0; d < row.size(); ++d) {
      if (skeleton.dofs()[d].kind == posec::DofKind::Angle) {
        row[d] = f == 2 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
      }
    }
  }
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, 19, batched(skeleton, clip, 0, 19)).mismatches, 0U);
  });
}

// evaluate_clip on a clip big enough to be split over threads: the same bits for every thread
// count, and the scalar result within tolerance.
TEST(FkBatch, ClipSplitOverThreadsGivesTheSameBits) {
  const posec::Skeleton& skeleton = showcase();
  const std::size_t frames = 4099;
  const posec::Clip clip = random_clip(skeleton, frames, 7);
  const std::size_t joints = skeleton.joint_count();
  std::vector<posec::Affine> one(frames * joints);
  posec::evaluate_clip(skeleton, clip, 0, frames, one, 1);
  EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, frames, one).mismatches, 0U);
  EXPECT_EQ(std::memcmp(one.data(), batched(skeleton, clip, 0, frames).data(),
                        one.size() * sizeof(posec::Affine)),
            0);
  for (unsigned threads : {2U, 3U, 7U, 0U}) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    std::vector<posec::Affine> many(frames * joints);
    posec::evaluate_clip(skeleton, clip, 0, frames, many, threads);
    EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(posec::Affine)), 0);
  }
  // A sub-range starting off a batch boundary.
  std::vector<posec::Affine> part(1001 * joints);
  posec::evaluate_clip(skeleton, clip, 333, 1001, part, 2);
  EXPECT_EQ(std::memcmp(part.data(), one.data() + 333 * joints, part.size() * sizeof(posec::Affine)), 0);
}

// The 30-joint, 3-DoF Euler case of the benchmark, deep chains included, at ±4π.
TEST(FkBatch, EulerChainMatchesScalar) {
  std::string joints;
  const char* orders[] = {"xyz", "zxy", "yzx", "zyx", "xzy", "yxz"};
  for (int j = 0; j < 30; ++j) {
    if (j > 0) joints += ", ";
    joints += R"({"name": "j)" + std::to_string(j) + R"(", "type": ")" + (j == 0 ? "free" : "ball") +
              R"(", "rotation": ")" + orders[j % 6] + R"(", "offset": [0.1, 0.2, -0.05])";
    if (j > 0) joints += R"(, "parent": "j)" + std::to_string(j < 15 ? j - 1 : j - 8) + R"(")";
    joints += "}";
  }
  const posec::Skeleton skeleton = posec::read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"}, "joints": [)" +
          joints + "]}",
      "euler30.skeleton.json");
  const posec::Clip clip = random_clip(skeleton, 77, 8);
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, 77, batched(skeleton, clip, 0, 77)).mismatches, 0U);
  });
}

TEST(FkBatch, ReportsItsTarget) {
  const std::string target = posec::fk_simd_target();
  EXPECT_FALSE(target.empty());
  EXPECT_GE(posec::fk_batch_frames(), 1U);
  EXPECT_LE(posec::fk_batch_frames(), 8U);
  std::printf("  batched FK dispatches to %s, %zu frames per pass\n", target.c_str(),
              posec::fk_batch_frames());
}

}  // namespace

// Every channel op in the forms BVH and the joint types do not produce: constants (rotations,
// translations, scales, shears, quaternions), general axes for every op, translations after
// rotations, −0 offsets. The ops are one definition for both paths (channel_ops-inl.h); this is
// where the two number types meet on all of them.
TEST(FkBatch, ConstantAndGeneralAxisChannelsMatchScalar) {
  const posec::Skeleton skeleton = posec::read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"}, "joints": [
        {"name": "r", "type": "custom", "offset": [-0.0, -0.0, 0.0], "channels": [
           {"op": "translate", "axis": [1, 2, -2], "name": "tv"}, "tx", "ry",
           {"op": "rotate", "axis": [0, 0.6, 0.8], "value": 0.7},
           {"op": "translate", "axis": [0.3, 0.4, 1.2], "value": 0.25},
           {"op": "rotate", "axis": [3, -1, 2], "name": "tilt"}, "tz"]},
        {"name": "a", "parent": "r", "type": "custom", "offset": [0.1, -0.0, 0.3], "channels": [
           {"op": "scale", "axis": [1, 1, 1], "name": "s"}, {"op": "scale", "axis": [0, 3, 4], "value": 1.3},
           {"op": "rotate", "axis": "x", "value": 0.3}, "rz", {"op": "quaternion", "value": [1, 2, 3, 4]},
           {"op": "shear", "axis": "xz", "value": 0.25}, {"op": "shear", "axis": "zy", "name": "k"},
           {"op": "quaternion", "name": "q"}, "sx", "tz"]},
        {"name": "v", "parent": "a", "type": "volume", "axis": [1, -1, 2], "offset": [0, 0.2, 0]},
        {"name": "c", "parent": "v", "type": "screw", "axis": [1, 1, 1], "pitch": 0.3, "offset": [0, 0.1, 0]},
        {"name": "h", "parent": "c", "type": "shear", "terms": ["xy", "zx", "yz"], "offset": [0, 0.1, 0]},
        {"name": "m", "parent": "h", "type": "scale", "axis": [0, 1, 1], "offset": [0, 0.1, 0]},
        {"name": "tip", "parent": "m", "type": "fixed", "offset": [-0.0, 0.1, -0.0]}]})",
      "channels.skeleton.json");
  const posec::Clip clip = random_clip(skeleton, 37, 9);
  posec::test::for_each_simd_target([&] {
    EXPECT_EQ(compare_with_scalar(skeleton, clip, 0, 37, batched(skeleton, clip, 0, 37)).mismatches, 0U);
  });
}

// ---------------------------------------------------------------------------------------------
// FkPlan and FkWorkspace: the same bits as the calls on a Skeleton, whatever the workspace served
// before.

std::vector<posec::Affine> planned(const posec::FkPlan& plan, const posec::Clip& clip, std::size_t first,
                                   std::size_t count, posec::FkWorkspace& workspace) {
  std::vector<posec::Affine> world(count * plan.joint_count());
  posec::evaluate_poses(
      plan, std::span(clip.values.data() + first * clip.dof_count, count * clip.dof_count), world, workspace);
  return world;
}

bool same_bits(const std::vector<posec::Affine>& a, const std::vector<posec::Affine>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(posec::Affine)) == 0;
}

TEST(FkPlan, CountsTheSkeleton) {
  const posec::FkPlan plan(showcase());
  EXPECT_EQ(plan.joint_count(), showcase().joint_count());
  EXPECT_EQ(plan.dof_count(), showcase().dof_count());
}

TEST(FkPlan, SameBitsAsTheSkeletonCallsOnEveryTarget) {
  const posec::Skeleton& skeleton = showcase();
  const posec::Clip clip = random_clip(skeleton, 203, 10);
  const posec::FkPlan plan(skeleton);
  posec::FkWorkspace workspace;
  posec::test::for_each_simd_target([&] {
    EXPECT_TRUE(same_bits(planned(plan, clip, 0, 203, workspace), batched(skeleton, clip, 0, 203)));
    EXPECT_TRUE(same_bits(planned(plan, clip, 5, 3, workspace), batched(skeleton, clip, 5, 3)));
  });
}

TEST(FkPlan, ClipOverThreadsGivesTheSameBits) {
  const posec::Skeleton& skeleton = showcase();
  const std::size_t frames = 4099;
  const posec::Clip clip = random_clip(skeleton, frames, 11);
  const std::size_t joints = skeleton.joint_count();
  std::vector<posec::Affine> expected(frames * joints);
  posec::evaluate_clip(skeleton, clip, 0, frames, expected, 1);
  const posec::FkPlan plan(skeleton);
  posec::FkWorkspace workspace;
  for (unsigned threads : {1U, 2U, 3U, 7U, 0U, 1U}) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    std::vector<posec::Affine> world(frames * joints);
    posec::evaluate_clip(plan, clip, 0, frames, world, workspace, threads);
    EXPECT_TRUE(same_bits(world, expected));
  }
}

// One workspace, chunk after chunk of varying sizes and thread counts, then a larger skeleton and
// the first one again: it grows as needed and its history never shows in a result.
TEST(FkPlan, WorkspaceServesChunksAndOtherSkeletons) {
  const posec::Skeleton& small = showcase();
  const posec::Skeleton large = posec::read_skeleton_json(
      posec::test::read_text(posec::test::source_dir() / "samples/humanoid/humanoid.skeleton.json"),
      "humanoid.skeleton.json");
  const posec::Clip small_clip = random_clip(small, 3000, 12);
  const posec::Clip large_clip = random_clip(large, 3000, 13);
  const posec::FkPlan small_plan(small);
  const posec::FkPlan large_plan(large);
  posec::FkWorkspace workspace;
  auto check = [&](const posec::Skeleton& skeleton, const posec::FkPlan& plan, const posec::Clip& clip) {
    std::size_t first = 0;
    for (std::size_t count : {1U, 7U, 64U, 2500U, 3U}) {
      SCOPED_TRACE(::testing::Message() << skeleton.name() << ", frames [" << first << ", " << first + count << ")");
      std::vector<posec::Affine> expected(count * skeleton.joint_count());
      posec::evaluate_clip(skeleton, clip, first, count, expected, 1);
      std::vector<posec::Affine> world(expected.size());
      posec::evaluate_clip(plan, clip, first, count, world, workspace, 2);
      EXPECT_TRUE(same_bits(world, expected));
      EXPECT_TRUE(same_bits(planned(plan, clip, first, count, workspace), expected));
      first = (first + count) % 400;
    }
  };
  check(small, small_plan, small_clip);
  check(large, large_plan, large_clip);
  check(small, small_plan, small_clip);
}

// The plan copies what it needs: it works after its skeleton is gone, and copies agree.
TEST(FkPlan, OutlivesItsSkeleton) {
  const posec::Clip clip = random_clip(showcase(), 21, 14);
  const std::vector<posec::Affine> expected = batched(showcase(), clip, 0, 21);
  auto skeleton = std::make_unique<posec::Skeleton>(showcase());
  const posec::FkPlan plan(*skeleton);
  skeleton.reset();
  const posec::FkPlan copy = plan;
  posec::FkWorkspace workspace;
  EXPECT_TRUE(same_bits(planned(plan, clip, 0, 21, workspace), expected));
  EXPECT_TRUE(same_bits(planned(copy, clip, 0, 21, workspace), expected));
  posec::FkWorkspace moved = std::move(workspace);
  EXPECT_TRUE(same_bits(planned(plan, clip, 0, 21, moved), expected));
}

// No DoFs: every frame is the rest pose, as many frames as world holds.
TEST(FkPlan, SkeletonWithoutDofs) {
  const posec::Skeleton skeleton = posec::read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "joints": [
           {"name": "a", "type": "fixed", "offset": [0, 1, 0]},
           {"name": "b", "parent": "a", "type": "fixed", "offset": [0.5, 0, -0.0]}]})",
      "fixed.skeleton.json");
  const posec::FkPlan plan(skeleton);
  EXPECT_EQ(plan.dof_count(), 0U);
  posec::FkWorkspace workspace;
  std::vector<posec::Affine> world(3 * 2);
  posec::evaluate_poses(plan, {}, world, workspace);
  std::vector<posec::Affine> rest(2);
  posec::evaluate_pose(skeleton, {}, rest);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(std::memcmp(world.data() + f * 2, rest.data(), 2 * sizeof(posec::Affine)), 0) << "frame " << f;
  }
}

TEST(FkPlan, ZeroFramesWritesNothing) {
  const posec::FkPlan plan(showcase());
  posec::FkWorkspace workspace;
  std::vector<posec::Affine> none;
  posec::evaluate_poses(plan, {}, none, workspace);
  const posec::Clip clip = random_clip(showcase(), 3, 15);
  posec::evaluate_clip(plan, clip, 1, 0, none, workspace, 2);
  SUCCEED();
}
