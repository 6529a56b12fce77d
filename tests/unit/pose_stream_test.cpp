// Pose files read a piece at a time (PoseStream, and compile() streaming them into glTF) must give
// exactly what reading them whole gives: the same values to the bit, the same first error at the
// same place, the same warnings and the same output bytes.
#include <gtest/gtest.h>


#include <bit>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "posec/pipeline/compile.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

std::filesystem::path humanoid_dir() { return test::source_dir() / "samples/humanoid"; }

// The humanoid's walk repeated for `frames` frames with a time column, lines ending in LF or
// CRLF, blank lines, empty cells (rest values), a quoted cell, and now and then a knee bent past
// its limit, so that the clip runs over several of the reader's pieces and its limits matter.
std::string long_walk_csv(std::size_t frames) {
  std::istringstream walk(test::read_text(humanoid_dir() / "walk.pose.csv"));
  std::string header;
  std::getline(walk, header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(walk, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!cells.empty()) rows.push_back(cells);
  }
  std::string text = header + "\n";
  char time[32];
  for (std::size_t f = 0; f < frames; ++f) {
    std::vector<std::string> cells = rows[f % rows.size()];
    std::snprintf(time, sizeof time, "%.12g", static_cast<double>(f) / 30.0);
    cells[0] = time;
    if (f % 97 == 5) cells[17] = "170";       // lowerleg_l.angle, past its limit
    if (f % 31 == 3) cells[9].clear();        // head.ry at rest
    if (f % 53 == 7) cells[2] = "\"" + cells[2] + "\"";
    for (std::size_t c = 0; c < cells.size(); ++c) text += (c ? "," : "") + cells[c];
    text += f % 3 == 0 ? "\r\n" : "\n";
    if (f % 1000 == 999) text += "\n";
  }
  return text;
}

class PoseStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    skeleton_ = read_skeleton_json(test::read_text(humanoid_dir() / "humanoid.skeleton.json"), "humanoid");
  }
  std::string write(const std::string& name, const std::string& text) const { return scratch_.write(name, text); }
  // Reads the file through a stream with `head_bytes` read up front, so that the pieces break the
  // text at head + k MiB.
  Clip read_streamed(const std::string& path, std::size_t head_bytes) const {
    InputStream input(path);
    std::string head;
    (void)input.read_more(head, head_bytes);
    auto stream = open_pose_csv_stream(input, std::move(head), skeleton_, {}, {});
    return read_all(*stream, skeleton_.dof_count());
  }

  test::ScratchDir scratch_{"posec_pose_stream"};
  const std::filesystem::path& dir_ = scratch_.path();
  Skeleton skeleton_;
};

Diagnostic first_diagnostic(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.diagnostics().at(0);
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

TEST_F(PoseStreamTest, PiecesGiveTheWholeTextsBits) {
  const std::string text = long_walk_csv(20000);
  ASSERT_GT(text.size(), 2u << 20);
  const std::string path = write("walk.csv", text);
  const Clip whole = read_pose_csv(text, path, skeleton_, {}, {});
  ASSERT_EQ(whole.frame_count(), 20000u);
  for (const std::size_t head : {std::size_t{1}, std::size_t{17}, std::size_t{65536}, std::size_t{1000003}}) {
    SCOPED_TRACE("head " + std::to_string(head));
    const Clip streamed = read_streamed(path, head);
    ASSERT_EQ(streamed.frame_count(), whole.frame_count());
    EXPECT_TRUE(streamed.rate == whole.rate);
    ASSERT_EQ(streamed.values.size(), whole.values.size());
    for (std::size_t i = 0; i < whole.values.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(streamed.values[i]), std::bit_cast<std::uint64_t>(whole.values[i]))
          << "value " << i;
    }
  }
}

TEST_F(PoseStreamTest, SameErrorsWherePiecesBreak) {
  std::string bad_number = long_walk_csv(15000);
  bad_number.insert(bad_number.rfind("\n", bad_number.size() - 2000) + 1, "0.5,1,2,x3\n");
  std::string uneven_time = long_walk_csv(15000);
  uneven_time += "700,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  for (const std::string& text : {bad_number, uneven_time}) {
    const std::string path = write("bad.csv", text);
    const Diagnostic whole = first_diagnostic([&] { (void)read_pose_csv(text, path, skeleton_, {}, {}); });
    // A bad row is found where it is; uneven times only once the last time gives the spacing.
    EXPECT_GT(whole.line, text == bad_number ? 14000u : 2u) << whole.to_string();
    for (const std::size_t head : {std::size_t{1}, std::size_t{65536}, std::size_t{1000003}}) {
      const Diagnostic streamed = first_diagnostic([&] { (void)read_streamed(path, head); });
      EXPECT_EQ(streamed.to_string(), whole.to_string());
    }
  }
}

void collect(void* context, const std::string& message) {
  static_cast<std::vector<std::string>*>(context)->push_back(message);
}

// compile() streams pose files into glTF when the skeleton allows, and holds them whole when told
// to. Both must write the same bytes and warn the same, for every option on that path.
TEST_F(PoseStreamTest, CompileWritesWhatTheWholeClipPathWrites) {
  const std::string walk = write("walk.pose.csv", long_walk_csv(6000));
  const std::string sample_json = (humanoid_dir() / "walk.pose.json").string();
  const std::string showcase = (test::source_dir() / "samples/showcase/showcase.skeleton.json").string();
  const std::string sweep = (test::source_dir() / "samples/showcase/sweep.pose.csv").string();
  const std::string humanoid = (humanoid_dir() / "humanoid.skeleton.json").string();
  struct Variant {
    const char* name;
    std::string skeleton;
    std::vector<std::string> poses;
    std::string extension;
    void (*set)(CompileOptions&);
  };
  const Variant variants[] = {
      {"glb", humanoid, {walk}, ".glb", [](CompileOptions&) {}},
      {"two clips, CSV and JSON", humanoid, {walk, sample_json}, ".glb", [](CompileOptions&) {}},
      {"mm, z up, named, 24 fps, one thread, limits warned", humanoid, {walk}, ".glb",
       [](CompileOptions& o) {
         o.write.length_unit = LengthUnit::Millimetre;
         o.write.gltf.up = UpAxis::Z;
         o.write.clip_name = "take";
         o.clip.fps = 24.0;
         o.write.threads = 1;
         o.clip.limits = LimitPolicy::Warn;
       }},
      {"gltf with its .bin, keeping constants", humanoid, {walk}, ".gltf",
       [](CompileOptions& o) { o.write.gltf.keep_constant = true; }},
      {"a skeleton that needs helper nodes, read whole", showcase, {sweep}, ".glb", [](CompileOptions&) {}},
  };
  for (const Variant& variant : variants) {
    SCOPED_TRACE(variant.name);
    std::vector<std::string> warned[2];
    CompileOptions options;
    options.skeleton_path = variant.skeleton;
    options.pose_paths = variant.poses;
    variant.set(options);
    options.write.output_path = (dir_ / ("streamed" + variant.extension)).string();
    options.read.warnings = {collect, &warned[0]};
    compile(options);
    CompileOptions whole = options;
    whole.hold_whole = true;
    whole.write.output_path = (dir_ / ("whole" + variant.extension)).string();
    whole.read.warnings = {collect, &warned[1]};
    compile(whole);
    std::string streamed = test::read_text(dir_ / ("streamed" + variant.extension));
    if (variant.extension == ".gltf") {
      const auto uri = streamed.find("\"streamed.bin\"");
      ASSERT_NE(uri, std::string::npos);
      streamed.replace(uri, 14, "\"whole.bin\"");
      ASSERT_TRUE(test::read_text(dir_ / "streamed.bin") == test::read_text(dir_ / "whole.bin"));
    }
    ASSERT_TRUE(streamed == test::read_text(dir_ / ("whole" + variant.extension)));
    EXPECT_EQ(warned[0], warned[1]);
    EXPECT_TRUE(variant.skeleton != humanoid || !warned[0].empty());  // the knee past its limit
  }
}

TEST_F(PoseStreamTest, ALimitErrorInAStreamedRunNamesItsLineAndWritesNothing) {
  const std::string walk = write("walk.pose.csv", long_walk_csv(3000));
  CompileOptions options;
  options.skeleton_path = (humanoid_dir() / "humanoid.skeleton.json").string();
  options.pose_paths = {walk};
  options.clip.limits = LimitPolicy::Error;
  options.write.output_path = (dir_ / "out.glb").string();
  const Diagnostic d = first_diagnostic([&] { compile(options); });
  EXPECT_EQ(d.file, walk);
  EXPECT_EQ(d.line, 7u);  // frame 5: the header, then frames 0..5, one a line
  EXPECT_NE(d.message.find("lowerleg_l.angle = 170 at frame 5 is outside its limits"), std::string::npos)
      << d.to_string();
  EXPECT_FALSE(std::filesystem::exists(options.write.output_path));
}

}  // namespace
}  // namespace posec
