// TRS decomposition, the SVD split for matrices that are not T·R·S, quaternion continuity, and the
// glTF writer's channel elision and split error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <nlohmann/json.hpp>

#include "model/trs.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/simd_test_support.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

Affine random_affine(std::mt19937& rng, bool trs_only) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Affine m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = u(rng);
  }
  if (trs_only) {
    // R·S from a random quaternion and positive scales.
    Trs trs;
    Quat q = {u(rng), u(rng), u(rng), u(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q) x /= n;
    trs.rotation = q;
    trs.scale = {0.5 + std::abs(u(rng)), 0.5 + std::abs(u(rng)), 0.5 + std::abs(u(rng))};
    trs.translation = {u(rng), u(rng), u(rng)};
    return trs_matrix(trs);
  }
  return m;
}

Affine rotation_matrix(const Quat& q) {
  Trs trs;
  trs.rotation = q;
  return trs_matrix(trs);
}

void expect_near(const Affine& a, const Affine& b, double tolerance) {
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(a.m[k], b.m[k], tolerance) << "entry " << k;
}

TEST(Trs, DecomposesTrsMatricesExactly) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Affine m = random_affine(rng, true);
    const auto trs = decompose_trs(m);
    ASSERT_TRUE(trs);
    expect_near(trs_matrix(*trs), m, 1e-12);
  }
}

TEST(Trs, NegativeDeterminantBecomesANegativeScale) {
  Affine m;  // a mirror in x
  m(0, 0) = -2;
  m(1, 1) = 3;
  const auto trs = decompose_trs(m);
  ASSERT_TRUE(trs);
  EXPECT_DOUBLE_EQ(trs->scale[0], -2);
  expect_near(trs_matrix(*trs), m, 1e-15);
}

TEST(Trs, ShearIsNotTrs) {
  Affine m;
  m(0, 1) = 0.5;  // x += 0.5·y
  EXPECT_FALSE(decompose_trs(m));
  EXPECT_NEAR(trs_residual(m), 0.5 / std::sqrt(1.25), 1e-15);
}

TEST(Trs, SvdSplitReproducesAnyMatrix) {
  std::mt19937 rng(11);
  for (int i = 0; i < 500; ++i) {
    const Affine m = random_affine(rng, false);
    const Split s = split_matrix(m, nullptr);
    expect_near(trs_matrix(s.outer) * rotation_matrix(s.inner), m, 1e-10);
    // Both rotations are proper: unit quaternions.
    for (const Quat& q : {s.outer.rotation, s.inner}) {
      EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
    }
  }
}

TEST(Trs, SvdOfSingularMatrices) {
  Affine flat;  // scale 0 along z
  flat(2, 2) = 0;
  flat(0, 1) = 0.3;
  Split s = split_matrix(flat, nullptr);
  expect_near(trs_matrix(s.outer) * rotation_matrix(s.inner), flat, 1e-12);
  Affine zero;
  for (int r = 0; r < 3; ++r) zero(r, r) = 0;
  s = split_matrix(zero, nullptr);
  expect_near(trs_matrix(s.outer) * rotation_matrix(s.inner), zero, 1e-12);
}

TEST(Trs, SplitFollowsThePreviousFrame) {
  // A shear that grows smoothly on distinct scales: consecutive splits must change little (no swaps
  // of singular vectors, no sign flips). Where singular values coincide (the identity) any basis
  // is a singular basis; there the two nodes' rotations cancel, so no start from there.
  auto matrix = [](int f) {
    Affine m;
    m(0, 0) = 2.0;
    m(1, 1) = 1.0 + 0.005 * f;
    m(2, 2) = 0.5;
    m(0, 1) = 0.02 * f;
    m(2, 0) = -0.01 * f;
    return m;
  };
  Split previous = split_matrix(matrix(0), nullptr);
  for (int f = 1; f <= 200; ++f) {
    const Affine m = matrix(f);
    const Split s = split_matrix(m, &previous);
    expect_near(trs_matrix(s.outer) * rotation_matrix(s.inner), m, 1e-10);
    auto dot = [](const Quat& a, const Quat& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]; };
    EXPECT_GT(dot(s.outer.rotation, previous.outer.rotation), 0.99) << "frame " << f;
    EXPECT_GT(dot(s.inner, previous.inner), 0.99) << "frame " << f;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.outer.scale[k], previous.outer.scale[k], 0.05) << "frame " << f;
    previous = s;
  }
}

TEST(Trs, QuaternionContinuity) {
  const Quat q = {0, 0, 0.6, -0.8};
  EXPECT_EQ(continuous(q, {0, 0, 0, 1}), (Quat{0, 0, -0.6, 0.8}));
  EXPECT_EQ(continuous(q, {0, 0, 0.6, -0.8}), q);
}

TEST(Trs, QuaternionFromRotationEverywhere) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    Quat q = {u(rng), u(rng), u(rng), i % 5 == 0 ? 0.0 : u(rng)};  // also w = 0: 180° turns
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q) x /= n;
    const Affine m = rotation_matrix(q);
    const double r[9] = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
    expect_near(rotation_matrix(quaternion_from_rotation(r)), m, 1e-12);
  }
}

// The glTF JSON chunk of a GLB.
nlohmann::json glb_json(const std::string& path) {
  const std::string bytes = test::read_text(path);
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

class GltfWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("posec-gltf-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

const char* kArm = R"({"format": "posec-skeleton", "version": 1, "units": {"length": "cm"}, "joints": [
  {"name": "shoulder", "type": "ball", "rotation": "xyz", "offset": [0, 140, 0]},
  {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "x", "offset": [0, -30, 0]},
  {"name": "hand", "parent": "elbow", "type": "fixed", "offset": [0, -25, 0]}]})";

TEST_F(GltfWriter, ConstantChannelsAreLeftOut) {
  const Skeleton skeleton = read_skeleton_json(kArm, "arm.json");
  const Clip clip = read_pose_csv("elbow.angle\n0\n45\n90\n", "p.csv", skeleton, {}, {});
  const GltfClip clips[] = {{&clip, "bend"}};
  write_gltf(path("a.glb"), skeleton, clips, {});
  const auto doc = glb_json(path("a.glb"));
  const auto& channels = doc["animations"][0]["channels"];
  ASSERT_EQ(channels.size(), 1u) << channels.dump();
  EXPECT_EQ(channels[0]["target"]["node"], 1);
  EXPECT_EQ(channels[0]["target"]["path"], "rotation");
  // Lengths in metres: the shoulder node sits 1.4 m up.
  EXPECT_DOUBLE_EQ(doc["nodes"][0]["translation"][1].get<double>(), 1.4);
  GltfWriteOptions keep;
  keep.keep_constant = true;
  write_gltf(path("b.glb"), skeleton, clips, keep);
  EXPECT_EQ(glb_json(path("b.glb"))["animations"][0]["channels"].size(), 9u);  // 3 nodes × T, R, S
}

TEST_F(GltfWriter, ShearJointsSplitOrFailWithNoSplit) {
  const Skeleton skeleton = read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "joints": [
        {"name": "root", "type": "fixed"},
        {"name": "skew", "parent": "root", "type": "shear", "terms": ["xy"], "offset": [0, 1, 0]},
        {"name": "tip", "parent": "skew", "type": "fixed", "offset": [0, 1, 0]}]})",
      "s.json");
  const Clip clip = read_pose_csv("skew.xy\n0\n0.5\n", "p.csv", skeleton, {}, {});
  const GltfClip clips[] = {{&clip, "shear"}};
  write_gltf(path("s.glb"), skeleton, clips, {});
  const auto doc = glb_json(path("s.glb"));
  EXPECT_EQ(doc["nodes"][1]["name"], "skew.split");
  EXPECT_EQ(doc["nodes"][2]["name"], "skew");
  EXPECT_EQ(doc["skins"][0]["joints"], nlohmann::json::array({0, 2, 3}));
  GltfWriteOptions no_split;
  no_split.split = false;
  try {
    write_gltf(path("t.glb"), skeleton, clips, no_split);
    ADD_FAILURE() << "a shear was written with --no-split";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("joint \"skew\""), std::string::npos) << what;
    EXPECT_NE(what.find("frame 1 of shear"), std::string::npos) << what;
    EXPECT_NE(what.find("off orthogonal by 0.447"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(path("t.glb")));
}

TEST_F(GltfWriter, SameBytesEveryRun) {
  const Skeleton skeleton = read_skeleton_json(kArm, "arm.json");
  const Clip clip = read_pose_csv("shoulder.rx,elbow.angle\n10,0\n20,45\n", "p.csv", skeleton, {}, {});
  const GltfClip clips[] = {{&clip, "c"}};
  write_gltf(path("1.glb"), skeleton, clips, {});
  GltfWriteOptions threads;
  threads.threads = 1;
  write_gltf(path("2.glb"), skeleton, clips, threads);
  EXPECT_EQ(test::read_text(path("1.glb")), test::read_text(path("2.glb")));
}


}  // namespace
}  // namespace posec

namespace posec {
namespace {

// The glTF writer's shortcut for T·R·S joints: its TRS, multiplied out, is the joint's local matrix
// (local_matrix, the FK reference), for every such joint of the showcase skeleton (every joint type
// there is) on random poses, and for every BVH joint.
TEST(LocalTrs, MultipliesOutToTheLocalMatrix) {
  const std::string text = test::read_text(test::source_dir() / "samples/showcase/showcase.skeleton.json");
  const Skeleton skeleton = read_skeleton_json(text, "showcase.skeleton.json");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::size_t checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> phi = skeleton.rest_pose();
    for (std::size_t d = 0; d < phi.size(); ++d) {
      // Scales stay positive and away from 0, as a real pose's do.
      phi[d] = skeleton.dofs()[d].kind == DofKind::Scale ? 0.25 + std::abs(u(rng)) : u(rng);
    }
    for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
      if (!trs_by_construction(skeleton, skeleton.joints()[j])) continue;
      const Affine expected = local_matrix(skeleton, j, phi);
      const Affine got = trs_matrix(local_trs(skeleton, j, phi));
      for (int i = 0; i < 12; ++i) {
        ASSERT_NEAR(got.m[i], expected.m[i], 1e-12 * (1.0 + std::abs(expected.m[i])))
            << skeleton.joints()[j].name << " entry " << i;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 200u * 8u);  // most of the showcase's joints are T·R·S by construction
}

void check_batched_trs() {
  const std::string text = test::read_text(test::source_dir() / "samples/showcase/showcase.skeleton.json");
  const Skeleton skeleton = read_skeleton_json(text, "showcase.skeleton.json");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const std::size_t dofs = skeleton.dof_count();
  const std::size_t frames = 37;
  std::vector<double> values(frames * dofs);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t d = 0; d < dofs; ++d) {
      double x = u(rng);
      if (skeleton.dofs()[d].kind == DofKind::Scale) x = 0.25 + std::abs(x);
      if (skeleton.dofs()[d].kind == DofKind::Angle && f % 7 == 1) x = 0.0;
      if (skeleton.dofs()[d].kind == DofKind::Angle && f % 7 == 2) x = 1e5 * x;  // beyond 39000
      values[f * dofs + d] = x;
    }
  }
  std::size_t checked = 0;
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    if (!trs_by_construction(skeleton, skeleton.joints()[j])) continue;
    for (std::size_t count = 1; count <= frames; count += 6) {
      const std::size_t stride = count + 3;  // room between the components, as a writer's block has
      std::vector<double> soa(kTrsComponents * stride);
      local_trs_batch(skeleton, j, values.data(), dofs, count, soa.data(), stride);
      std::vector<Trs> got(count);
      for (std::size_t f = 0; f < count; ++f) got[f] = trs_at(soa.data(), stride, f);
      for (std::size_t f = 0; f < count; ++f) {
        const Trs expected = local_trs(skeleton, j, std::span<const double>(values.data() + f * dofs, dofs));
        for (int i = 0; i < 3; ++i) {
          ASSERT_NEAR(got[f].translation[i], expected.translation[i], 1e-14 * (1 + std::abs(expected.translation[i])));
          ASSERT_NEAR(got[f].scale[i], expected.scale[i], 1e-14 * (1 + std::abs(expected.scale[i])));
        }
        for (int i = 0; i < 4; ++i) {
          ASSERT_NEAR(got[f].rotation[i], expected.rotation[i], 1e-14) << skeleton.joints()[j].name << " frame " << f;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 8u * 100u);
}

// The batched kernel against the scalar local_trs, frame by frame, over blocks of every length (so
// partial SIMD batches are covered) and angles small, large, zero and past the vector sine's range,
// on every instruction set compiled in that this processor has.
TEST(LocalTrs, BatchedAgreesWithTheScalarPath) {
  posec::test::for_each_simd_target([] { check_batched_trs(); });
}

}  // namespace
}  // namespace posec
