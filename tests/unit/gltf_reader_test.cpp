// glTF reader: posec's own GLB back into the same world matrices, and the interpolation modes
// (STEP, LINEAR, CUBICSPLINE) of a hand-made file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <filesystem>

#include "posec/fk.hpp"
#include "posec/gltf.hpp"
#include "posec/pose_reader.hpp"
#include "posec/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

std::string floats(std::initializer_list<float> values) {
  std::string bytes(values.size() * 4, '\0');
  std::size_t i = 0;
  for (float v : values) std::memcpy(bytes.data() + 4 * i++, &v, 4);
  return bytes;
}

TEST(GltfReader, InterpolationModes) {
  const std::string data = floats({0, 1}) + floats({0, 0, 0, 1, 2, 3}) +
                           floats({0, 0, 0, 0, 0, 0, 3, 0, 0, 3, 0, 0, 1, 0, 0, 0, 0, 0}) +
                           floats({0, 0, 0, 1, 0, 0, 0.70710678f, 0.70710678f});
  const std::string gltf = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "a", "children": [1]}, {"name": "b", "children": [2]}, {"name": "c"}],
    "skins": [{"joints": [0, 1, 2]}],
    "buffers": [{"byteLength": )" + std::to_string(data.size()) +
                           R"(, "uri": "data:application/octet-stream;base64,)" + base64(data) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24},
                    {"buffer": 0, "byteOffset": 32, "byteLength": 72}, {"buffer": 0, "byteOffset": 104, "byteLength": 32}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                  {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                  {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC3"},
                  {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC4"}],
    "animations": [{"name": "modes", "samplers": [
        {"input": 0, "output": 1, "interpolation": "STEP"},
        {"input": 0, "output": 2, "interpolation": "CUBICSPLINE"},
        {"input": 0, "output": 3}],
      "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                   {"sampler": 1, "target": {"node": 1, "path": "translation"}},
                   {"sampler": 2, "target": {"node": 2, "path": "rotation"}}]}]})";
  GltfReadOptions options;
  options.fps = 4.0;
  const GltfDocument doc = read_gltf(gltf, "modes.gltf", options, {});
  ASSERT_EQ(doc.skeleton.joint_count(), 3u);
  ASSERT_EQ(doc.clip.frame_count(), 5u);
  const auto a = *doc.skeleton.find_dof("a.tx");
  const auto b = *doc.skeleton.find_dof("b.tx");
  const auto cz = *doc.skeleton.find_dof("c.qz");
  const double step[] = {0, 0, 0, 0, 1};
  // Hermite with tangents 3 and 3 over one second: p(s) = 4s³ − 6s² + 3s.
  auto hermite = [](double s) { return 4 * s * s * s - 6 * s * s + 3 * s; };
  for (std::size_t f = 0; f < 5; ++f) {
    const double s = static_cast<double>(f) / 4.0;
    EXPECT_NEAR(doc.clip.frame(f)[a], step[f], 1e-7) << f;
    EXPECT_NEAR(doc.clip.frame(f)[b], hermite(s), 1e-6) << f;
    // Slerp from identity to 90° about z: the angle grows linearly.
    EXPECT_NEAR(doc.clip.frame(f)[cz], std::sin(s * std::numbers::pi / 4), 1e-6) << f;
  }
  EXPECT_DOUBLE_EQ(doc.clip.fps, 4.0);
}

TEST(GltfReader, BrokenFilesAreErrors) {
  EXPECT_THROW((void)read_gltf("not a gltf", "x.gltf", {}, {}), InputError);
  const std::string outside = R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}], "skins": [{"joints": [0]}],
    "buffers": [{"byteLength": 8, "uri": "data:application/octet-stream;base64,AAAAAAAAAAA="}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 100, "type": "SCALAR", "min": [0], "max": [1]},
                  {"bufferView": 0, "componentType": 5126, "count": 100, "type": "VEC3"}],
    "animations": [{"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]}]})";
  try {
    (void)read_gltf(outside, "o.gltf", {}, {});
    ADD_FAILURE() << "an accessor outside its buffer was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("o.gltf"), std::string::npos) << e.what();
  }
}

TEST(GltfReader, ReadsBackWhatTheWriterWrote) {
  const fs::path dir = fs::temp_directory_path() / ("posec-gltf-read-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path sample = test::source_dir() / "samples/showcase";
  const Skeleton skeleton = read_skeleton_json(test::read_text(sample / "showcase.skeleton.json"), "showcase");
  const Clip clip = read_pose_json(test::read_text(sample / "sweep.pose.json"), "sweep", skeleton, {}, {});
  const GltfClip clips[] = {{&clip, "sweep"}};
  const std::string path = (dir / "s.glb").string();
  write_gltf(path, skeleton, clips, {});
  const GltfDocument doc = read_gltf(test::read_text(path), path, {}, {});
  ASSERT_EQ(doc.skeleton.joint_count(), skeleton.joint_count());
  ASSERT_EQ(doc.clip.frame_count(), clip.frame_count());
  EXPECT_DOUBLE_EQ(doc.clip.fps, clip.fps);
  std::vector<Affine> a(skeleton.joint_count()), b(skeleton.joint_count());
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    evaluate_pose(skeleton, clip.frame(f), a);
    evaluate_pose(doc.skeleton, doc.clip.frame(f), b);
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
      EXPECT_EQ(doc.skeleton.joints[j].name, skeleton.joints[j].name);
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(a[j].m[k], b[j].m[k], 1e-5) << skeleton.joints[j].name << " frame " << f;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace posec
