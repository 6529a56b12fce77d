// Skinned meshes read from glTF: the joint boxes of a GLB written by posec, read back and skinned
// frame by frame, land on the boxes' corners computed here from the world-matrix CSV and the
// skeleton file's boxes; and a hand-made glTF's weights normalised with one warning, a joint index
// outside the skin refused at its JSON pointer.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "posec/formats/gltf.hpp"
#include "posec/model/skin_mesh.hpp"
#include "posec/pipeline/compile.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

struct Corner {
  double x, y, z;
};

// Each row of a world-matrix CSV (frame, time, joint, m00 … m33) as frame → joint → 12 numbers.
std::vector<std::map<std::string, std::array<double, 12>>> world_rows(const std::string& csv) {
  std::vector<std::map<std::string, std::array<double, 12>>> frames;
  for (const std::vector<std::string>& cells : test::csv_rows(csv)) {
    const auto frame = static_cast<std::size_t>(std::stoul(cells[0]));
    if (frames.size() <= frame) frames.resize(frame + 1);
    std::array<double, 12>& m = frames[frame][cells[2]];
    for (std::size_t k = 0; k < 12; ++k) m[k] = std::stod(cells[3 + k]);
  }
  return frames;
}

TEST(SkinnedMesh, BoxesOfAPosecGlbFollowTheWorldCsv) {
  const test::ScratchDir dir("posec_skinned_boxes");
  const std::string skeleton = (test::source_dir() / "samples/humanoid/humanoid.skeleton.json").string();
  CompileOptions o;
  o.skeleton_path = skeleton;
  o.pose_paths = {(test::source_dir() / "samples/humanoid/walk.pose.csv").string()};
  o.write.output_path = (dir.path() / "walk.glb").string();
  o.write.gltf.mesh = GltfMesh::Boxes;
  compile(o);
  o.write.output_path = (dir.path() / "walk.world.csv").string();
  compile(o);

  GltfReadOptions read;
  read.read_mesh = true;
  const std::string glb = test::read_text(dir.path() / "walk.glb");
  const GltfDocument document = read_gltf(glb, "walk.glb", read, {});
  ASSERT_TRUE(document.mesh.has_value());
  const SkinnedMesh& mesh = *document.mesh;
  const auto frames = world_rows(test::read_text(dir.path() / "walk.world.csv"));
  ASSERT_EQ(document.clip.frame_count(), frames.size());

  // The boxes as the skeleton file gives them (metres, as the CSV is).
  const nlohmann::json file = nlohmann::json::parse(test::read_text(skeleton));
  std::vector<std::pair<std::string, std::array<Corner, 8>>> boxes;
  for (const auto& joint : file["joints"]) {
    if (!joint.contains("box")) continue;
    std::array<Corner, 8> corners{};
    for (int k = 0; k < 8; ++k) {
      const auto pick = [&](int axis) { return joint["box"][(k >> axis) & 1 ? "max" : "min"][axis].get<double>(); };
      corners[static_cast<std::size_t>(k)] = {pick(0), pick(1), pick(2)};
    }
    boxes.emplace_back(joint["name"].get<std::string>(), corners);
  }
  ASSERT_EQ(mesh.vertex_count(), 8 * boxes.size());
  ASSERT_EQ(mesh.triangles.size(), 36 * boxes.size());

  const std::vector<std::uint32_t> joints = skin_joint_indices(document.skeleton, mesh);
  std::vector<Affine> world(document.skeleton.joint_count());
  std::vector<SkinMatrix> matrices(joints.size());
  std::vector<float> posed(mesh.positions.size());
  double worst = 0.0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::size_t dofs = document.clip.dof_count;
    evaluate_pose(document.skeleton, std::span(document.clip.values).subspan(f * dofs, dofs), world);
    skin_matrices(world, joints, mesh.inverse_bind, matrices);
    skin_vertices(matrices, mesh.vertices(), posed);
    for (const auto& [name, corners] : boxes) {
      const std::array<double, 12>& m = frames[f].at(name);
      for (const Corner& c : corners) {
        const double expect[3] = {m[0] * c.x + m[1] * c.y + m[2] * c.z + m[3], m[4] * c.x + m[5] * c.y + m[6] * c.z + m[7],
                                  m[8] * c.x + m[9] * c.y + m[10] * c.z + m[11]};
        double nearest = INFINITY;
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
          nearest = std::min(nearest, std::hypot(posed[3 * v] - expect[0], posed[3 * v + 1] - expect[1],
                                                 posed[3 * v + 2] - expect[2]));
        }
        worst = std::max(worst, nearest);
      }
    }
  }
  // Floats of metre-sized values, through the glTF's float rotations and inverse bind matrices.
  EXPECT_LT(worst, 2e-5);
}

// Two joints a → b, and a triangle skinned to them by `joints` and `weights` (three vertices, four
// of each).
std::string two_joint_gltf(const std::vector<std::uint16_t>& joints, std::initializer_list<float> weights) {
  std::string joint_bytes(joints.size() * 2, '\0');
  std::memcpy(joint_bytes.data(), joints.data(), joint_bytes.size());
  const std::string data = test::floats({0, 0, 0, 1, 0, 0, 0, 1, 0}) + joint_bytes + test::floats(weights);
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 2]}],
    "nodes": [{"name": "a", "children": [1]}, {"name": "b", "translation": [0, 1, 0]}, {"mesh": 0, "skin": 0}],
    "skins": [{"joints": [0, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2}}]}],
    "buffers": [{"byteLength": )" +
         std::to_string(data.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + test::base64(data) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24},
                    {"buffer": 0, "byteOffset": 60, "byteLength": 48}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "VEC4"},
                  {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"}]})";
}

void collect(void* context, const std::string& message) { static_cast<std::vector<std::string>*>(context)->push_back(message); }

TEST(SkinnedMesh, WeightsThatDoNotSumToOneAreNormalisedWithOneWarning) {
  GltfReadOptions read;
  read.read_mesh = true;
  std::vector<std::string> warnings;
  const std::string gltf = two_joint_gltf({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.3f, 0, 0, 0, 2, 0, 0});
  const GltfDocument document = read_gltf(gltf, "t.gltf", read, {collect, &warnings});
  ASSERT_TRUE(document.mesh.has_value());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("2 vertices with skin weights that do not sum to 1"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("/meshes/0/primitives/0/attributes/WEIGHTS_0, vertex 1"), std::string::npos) << warnings[0];
  const std::vector<float>& w = document.mesh->weights;
  EXPECT_FLOAT_EQ(w[4], 0.625f);
  EXPECT_FLOAT_EQ(w[5], 0.375f);
  EXPECT_FLOAT_EQ(w[9], 1.0f);
  EXPECT_EQ(document.mesh->joint_names, (std::vector<std::string>{"a", "b"}));
  // Nothing of the mesh is read when it is not asked for.
  EXPECT_FALSE(read_gltf(gltf, "t.gltf", {}, {}).mesh.has_value());
}

TEST(SkinnedMesh, AVertexWithoutWeightIsLeftOutWithItsTriangles) {
  GltfReadOptions read;
  read.read_mesh = true;
  std::vector<std::string> warnings;
  const std::string gltf = two_joint_gltf({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 0, 0, 0, 0});
  const GltfDocument document = read_gltf(gltf, "t.gltf", read, {collect, &warnings});
  ASSERT_TRUE(document.mesh.has_value());
  EXPECT_TRUE(document.mesh->triangles.empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 vertex with skin weights that are all 0 (the first at "
                             "/meshes/0/primitives/0/attributes/WEIGHTS_0, vertex 2): not drawn, nor their triangles"),
            std::string::npos)
      << warnings[0];
}

// glTF: an accessor without a buffer view (and not sparse) holds zeros.
TEST(SkinnedMesh, AnAccessorWithoutABufferViewHoldsZeros) {
  GltfReadOptions read;
  read.read_mesh = true;
  std::string gltf = two_joint_gltf({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0});
  const std::string position = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3")";
  ASSERT_NE(gltf.find(position), std::string::npos);
  gltf.replace(gltf.find(position), position.size(), R"({"componentType": 5126, "count": 3, "type": "VEC3")");
  const GltfDocument document = read_gltf(gltf, "t.gltf", read, {});
  ASSERT_TRUE(document.mesh.has_value());
  EXPECT_EQ(document.mesh->positions, std::vector<float>(9, 0.0f));
}

TEST(SkinnedMesh, AJointOutsideTheSkinIsAnErrorAtItsPointer) {
  GltfReadOptions read;
  read.read_mesh = true;
  const std::string gltf = two_joint_gltf({0, 0, 0, 0, 0, 5, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0});
  try {
    (void)read_gltf(gltf, "t.gltf", read, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/meshes/0/primitives/0/attributes/JOINTS_0"), std::string::npos) << what;
    EXPECT_NE(what.find("vertex 1 names joint 5 of a skin that has 2"), std::string::npos) << what;
  }
}

// Indices stored as floats could name any vertex, or none (7e22 was one the fuzzer found).
TEST(SkinnedMesh, IndicesOrJointsNotStoredAsUnsignedIntegersAreAnErrorAtTheirAccessor) {
  GltfReadOptions read;
  read.read_mesh = true;
  const std::string good = two_joint_gltf({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0});
  const auto replaced = [](std::string gltf, const std::string& from, const std::string& to) {
    EXPECT_NE(gltf.find(from), std::string::npos) << from;
    if (gltf.find(from) != std::string::npos) gltf.replace(gltf.find(from), from.size(), to);
    return gltf;
  };
  const std::string float_indices =
      replaced(replaced(good, R"("WEIGHTS_0": 2}})", R"("WEIGHTS_0": 2}, "indices": 3})"), R"("VEC4"}]})",
               R"("VEC4"}, {"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}]})");
  const std::string normalized_joints = replaced(good, R"("componentType": 5123, "count": 3, "type": "VEC4")",
                                                 R"("componentType": 5123, "normalized": true, "count": 3, "type": "VEC4")");
  const std::pair<std::string, std::string> cases[] = {
      {float_indices, "/accessors/3/componentType"},
      {normalized_joints, "/accessors/1/normalized"},
  };
  for (const auto& [gltf, pointer] : cases) {
    try {
      (void)read_gltf(gltf, "t.gltf", read, {});
      ADD_FAILURE() << "no error for " << pointer;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(pointer), std::string::npos) << what;
      EXPECT_NE(what.find("holds indices, which must be unsigned bytes, shorts or ints, not normalized"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace posec
