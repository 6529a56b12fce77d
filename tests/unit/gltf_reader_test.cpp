// glTF reader: posec's own GLB back into the same world matrices, and the interpolation modes
// (STEP, LINEAR, CUBICSPLINE) of a hand-made file.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <thread>

#include "posec/model/fk.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

using test::base64;
using test::floats;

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
  options.resample = FrameRate::per_second(4.0);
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
  EXPECT_DOUBLE_EQ(doc.clip.rate.fps(), 4.0);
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
  EXPECT_DOUBLE_EQ(doc.clip.rate.fps(), clip.rate.fps());
  std::vector<Affine> a(skeleton.joint_count()), b(skeleton.joint_count());
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    evaluate_pose(skeleton, clip.frame(f), a);
    evaluate_pose(doc.skeleton, doc.clip.frame(f), b);
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
      EXPECT_EQ(doc.skeleton.joints()[j].name, skeleton.joints()[j].name);
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(a[j].m[k], b[j].m[k], 1e-5) << skeleton.joints()[j].name << " frame " << f;
    }
  }
  fs::remove_all(dir);
}

// The diagnostic of a read that must fail: where (the JSON pointer) and what.
Diagnostic failure(const std::string& text, const std::string& path) {
  try {
    (void)read_gltf(text, path, {}, {});
  } catch (const InputError& e) {
    return e.diagnostics().front();
  }
  ADD_FAILURE() << path << " was read";
  return {};
}

TEST(GltfReader, ErrorsNameTheirJsonPointer) {
  const std::string good = R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a", "children": [1]}, {"name": "b"}], "skins": [{"joints": [0, 1]}]})";
  EXPECT_NO_THROW((void)read_gltf(good, "g.gltf", {}, {}));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  Diagnostic d = failure(with(R"("children": [1])", R"("children": [1, 7])"), "c.gltf");
  EXPECT_EQ(d.pointer, "/nodes/0/children/1");
  EXPECT_NE(d.message.find("node 7 does not exist"), std::string::npos) << d.message;
  d = failure(with(R"("joints": [0, 1])", R"("joints": [0, "b"])"), "j.gltf");
  EXPECT_EQ(d.pointer, "/skins/0/joints/1");
  d = failure(with(R"("version": "2.0")", R"("version": "1.0")"), "v.gltf");
  EXPECT_EQ(d.pointer, "/asset/version");
  d = failure(with(R"({"name": "b"})", R"({"name": "b", "translation": [1, 2]})"), "t.gltf");
  EXPECT_EQ(d.pointer, "/nodes/1/translation");
  // A syntax error is at its line and column; in a GLB, at its byte.
  d = failure("{\n  \"asset\": ,\n}", "s.gltf");
  EXPECT_EQ(d.line, 2u);
  EXPECT_EQ(d.column, 12u);
  std::string glb = "glTF";
  auto u32 = [&](std::uint32_t v) { for (int i = 0; i < 4; ++i) glb += static_cast<char>((v >> (8 * i)) & 255); };
  const std::string json = "{\"asset\": ,}   ";
  u32(2);
  u32(static_cast<std::uint32_t>(20 + json.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534A);
  glb += json;
  d = failure(glb, "s.glb");
  EXPECT_EQ(d.line, 0u);
  EXPECT_NE(d.message.find("GLB byte 30 (JSON chunk line 1, column 11)"), std::string::npos) << d.message;
  // A channel that tinygltf drops (no target node) does not shift the pointers of the others.
  const std::string data = floats({0, 1, 0, 0, 0, 0, 0, 0});
  const std::string animated = R"({"asset": {"version": "2.0"}, "skins": [{"joints": [0]}],
    "nodes": [{"name": "a", "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}],
    "buffers": [{"byteLength": 32, "uri": "data:application/octet-stream;base64,)" + base64(data) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR"},
                  {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}],
    "animations": [{"samplers": [{"input": 0, "output": 1}],
                    "channels": [{"sampler": 0, "target": {"path": "scale"}}, {"sampler": 0, "target": {"node": 0, "path": "scale"}}]}]})";
  d = failure(animated, "a.gltf");
  EXPECT_EQ(d.pointer, "/nodes/0/matrix") << d.message;
  EXPECT_NE(d.message.find("/animations/0/channels/1"), std::string::npos) << d.message;
}

// A folder with a .gltf whose one buffer has the given uri (and byteLength 8).
class ExternalBuffers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("posec-gltf-uri-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
    write(dir_ / "outside.bin", std::string(8, '\0'));
    write(dir_ / "in" / "short.bin", std::string(4, '\0'));
    write(dir_ / "in" / "good.bin", floats({0, 1}));
    fs::create_directories(dir_ / "in" / "sub");
    fs::create_symlink(dir_ / "outside.bin", dir_ / "in" / "link-out.bin");
    fs::create_symlink("good.bin", dir_ / "in" / "link-in.bin");
    fs::create_symlink("/dev/zero", dir_ / "in" / "zero.bin");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write(const fs::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
  }
  static std::string gltf(const std::string& uri) {
    return R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}], "skins": [{"joints": [0]}],
      "buffers": [{"byteLength": 8, "uri": ")" + uri + R"("}], "bufferViews": [{"buffer": 0, "byteLength": 8}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR"}],
      "animations": [{"samplers": [{"input": 0, "output": 0, "interpolation": "STEP"}],
                      "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}],
      "images": [{"uri": "../../../../etc/shadow"}, {"uri": "/dev/zero"}]})";
  }
  std::string path() const { return (dir_ / "in" / "a.gltf").string(); }
  Diagnostic refused(const std::string& uri) {
    const Diagnostic d = failure(gltf(uri), path());
    EXPECT_EQ(d.pointer, "/buffers/0/uri") << uri << ": " << d.message;
    return d;
  }

  fs::path dir_;
};

TEST_F(ExternalBuffers, AGoodFileBesideIsRead) {
  for (const char* uri : {"good.bin", "./sub/../good.bin", "link-in.bin", "%67ood.bin"}) {
    const GltfDocument doc = read_gltf(gltf(uri), path(), {}, {});  // images are never read
    ASSERT_EQ(doc.external_files.size(), 1u) << uri;
    EXPECT_EQ(doc.skeleton.joint_count(), 1u);
  }
}

TEST_F(ExternalBuffers, OnlyRegularFilesInsideTheFolder) {
  EXPECT_NE(refused("../outside.bin").message.find("climbs out"), std::string::npos);
  EXPECT_NE(refused("sub/../../outside.bin").message.find("climbs out"), std::string::npos);
  EXPECT_NE(refused((dir_ / "outside.bin").string()).message.find("absolute path"), std::string::npos);
  EXPECT_NE(refused("/dev/zero").message.find("absolute path"), std::string::npos);
  EXPECT_NE(refused("file:///etc/passwd").message.find("not a relative file name"), std::string::npos);
  EXPECT_NE(refused("link-out.bin").message.find("outside the glTF file's folder"), std::string::npos);
  EXPECT_NE(refused("zero.bin").message.find("outside the glTF file's folder"), std::string::npos);
  EXPECT_NE(refused("sub").message.find("a directory"), std::string::npos);
  EXPECT_NE(refused("short.bin").message.find("has 4 bytes, fewer than the buffer's byteLength 8"), std::string::npos);
  EXPECT_NE(refused("missing.bin").message.find("No such file"), std::string::npos);
}

TEST_F(ExternalBuffers, AFifoIsRefusedWithoutBlocking) {
  const fs::path fifo = dir_ / "in" / "fifo.bin";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  // Should the reader block opening the FIFO, the watchdog opens its other end after 10 s and the
  // test fails instead of hanging.
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  bool hung = false;
  std::thread watchdog([&] {
    std::unique_lock lock(mutex);
    if (!done_cv.wait_for(lock, std::chrono::seconds(10), [&] { return done; })) {
      hung = true;
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
    }
  });
  const Diagnostic d = refused("fifo.bin");
  {
    std::lock_guard lock(mutex);
    done = true;
  }
  done_cv.notify_one();
  watchdog.join();
  EXPECT_FALSE(hung);
  EXPECT_NE(d.message.find("a FIFO"), std::string::npos) << d.message;
}

}  // namespace
}  // namespace posec
