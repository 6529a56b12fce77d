// glTF files that are not skinned: the default scene's node forest read as the skeleton, --root by
// name, index, node<i> or JSON pointer, sparse accessors, and faults in parts posec does not use
// read past with one warning. The world positions expected are worked out by hand below.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "posec/formats/gltf.hpp"
#include "posec/model/fk.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

void collect(void* context, const std::string& message) { static_cast<std::vector<std::string>*>(context)->push_back(message); }

// base (at x = 1) → an unnamed node turned 90° about z → tip (2 up), and "stray", outside the scene.
// The animation moves tip from 0 to (0, 3, 0) over 1 s: its output is a sparse accessor without a
// buffer view (zeros) whose element 1 is replaced. Stray's channel has times that go back, which
// would be refused were it read. The camera has no type, and nothing posec reads uses it.
std::string plain_nodes_gltf(const std::string& sparse_index = "1") {
  const std::string data = test::floats({0, 1}) + test::floats({0, 3, 0}) + test::floats({1, 0}) +
                           std::string("\x00\x00\x00\x00", 4);
  std::string index_bytes(4, '\0');
  index_bytes[0] = static_cast<char>(std::stoi(sparse_index));
  const std::string bytes = data.substr(0, 28) + index_bytes;
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "base", "translation": [1, 0, 0], "children": [1]},
              {"rotation": [0, 0, 0.70710678118654752, 0.70710678118654752], "children": [2.0]},
              {"name": "tip", "translation": [0, 2, 0]},
              {"name": "stray"}],
    "cameras": [{}],
    "buffers": [{"byteLength": 32, "uri": "data:application/octet-stream;base64,)" +
         test::base64(bytes) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 12},
                    {"buffer": 0, "byteOffset": 20, "byteLength": 8}, {"buffer": 0, "byteOffset": 28, "byteLength": 4}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                  {"componentType": 5126, "count": 2, "type": "VEC3",
                   "sparse": {"count": 1, "indices": {"bufferView": 3, "componentType": 5121},
                              "values": {"bufferView": 1}}},
                  {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR"}],
    "animations": [{"samplers": [{"input": 0, "output": 1}, {"input": 2, "output": 1}],
                    "channels": [{"sampler": 0, "target": {"node": 2, "path": "translation"}},
                                 {"sampler": 1, "target": {"node": 3, "path": "translation"}}]}]})";
}

std::vector<Affine> world(const GltfDocument& doc, std::size_t frame) {
  std::vector<Affine> w(doc.skeleton.joint_count());
  evaluate_pose(doc.skeleton, doc.clip.frame(frame), w);
  return w;
}

TEST(GltfPlainNodes, TheSceneForestIsTheSkeletonAndSparseOutputsAreRead) {
  std::vector<std::string> warnings;
  const GltfDocument doc = read_gltf(plain_nodes_gltf(), "plain.gltf", {}, {collect, &warnings});
  ASSERT_EQ(doc.skeleton.joint_count(), 3u);
  EXPECT_EQ(doc.skeleton.joints()[0].name, "base");
  EXPECT_EQ(doc.skeleton.joints()[1].name, "node1");
  EXPECT_EQ(doc.skeleton.joints()[2].name, "tip");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("read despite 1 fault in parts posec does not use; the first: /cameras/0: missing required key \"type\""),
            std::string::npos)
      << warnings[0];
  ASSERT_EQ(doc.clip.frame_count(), 2u);
  // Frame 0: tip at its translation (0, 0, 0): the rotated node's origin, x = 1. Frame 1: tip at
  // (0, 3, 0), which the 90° turn about z takes to (−3, 0, 0), then 1 along x: (−2, 0, 0).
  const double expect[2][3] = {{1, 0, 0}, {-2, 0, 0}};
  for (std::size_t f = 0; f < 2; ++f) {
    const Affine tip = world(doc, f)[2];
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(tip(r, 3), expect[f][r], 1e-12) << "frame " << f << " row " << r;
  }
}

TEST(GltfPlainNodes, RootNamesANodeByNameIndexGeneratedNameOrPointer) {
  for (const std::string root : {"node1", "1", "/nodes/1"}) {
    GltfReadOptions options;
    options.root = root;
    const GltfDocument doc = read_gltf(plain_nodes_gltf(), "plain.gltf", options, {});
    ASSERT_EQ(doc.skeleton.joint_count(), 2u) << root;
    EXPECT_EQ(doc.skeleton.joints()[0].name, "node1") << root;
    EXPECT_EQ(doc.skeleton.joints()[1].name, "tip") << root;
  }
  // With stray a joint, its channel is read, and refused.
  GltfReadOptions stray;
  stray.root = "stray";
  EXPECT_THROW((void)read_gltf(plain_nodes_gltf(), "plain.gltf", stray, {}), InputError);
  for (const std::string wrong : {"node9", "9", "/nodes/01", "nodes", "/nodes/node1"}) {
    GltfReadOptions options;
    options.root = wrong;
    try {
      (void)read_gltf(plain_nodes_gltf(), "plain.gltf", options, {});
      ADD_FAILURE() << "no error for --root " << wrong;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("no node named \"" + wrong + "\" (nor a node index"), std::string::npos) << e.what();
    }
  }
}

// The expected message of a read that must fail.
std::string failure(const std::string& gltf) {
  try {
    (void)read_gltf(gltf, "bad.gltf", {}, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GltfPlainNodes, WhatCannotBeReadIsAnErrorAtItsPointer) {
  EXPECT_NE(failure(R"({"asset": {"version": "2.0"}, "materials": [{}]})")
                .find("bad.gltf: /nodes: the file has no nodes: nothing to convert"),
            std::string::npos);
  EXPECT_NE(failure(plain_nodes_gltf("2")).find("/accessors/1/sparse/indices: accessor 1 (animation output): sparse index 0 is 2, past its 2 elements"),
            std::string::npos)
      << failure(plain_nodes_gltf("2"));
}

}  // namespace
}  // namespace posec
