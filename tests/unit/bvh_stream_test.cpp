// The BVH reader fed a piece at a time from a file must read exactly what it reads from the whole
// text: the same values to the bit and the same errors at the same places, wherever the pieces
// break the text (inside a number, between the CR and LF of a line break, inside the header).
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <mutex>
#include <string>
#include <thread>

#include "formats/bvh_frame_sink.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/formats/input.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

// A two-joint BVH whose motion lines end in LF, CRLF or a lone CR, with blank lines between, and
// runs past several of the reader's one-megabyte pieces.
std::string long_bvh_text(std::size_t frames) {
  std::string text =
      "HIERARCHY\r\nROOT Hips\r\n{\r\n  OFFSET 1 2 3\r\n"
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
      "  JOINT Spine\r\n  {\r\n    OFFSET 0 10 0\r\n    CHANNELS 3 Zrotation Xrotation Yrotation\r\n"
      "    End Site\r\n    {\r\n      OFFSET 0 5 0\r\n    }\r\n  }\r\n}\r\nMOTION\r\nFrames: " +
      std::to_string(frames) + "\r\nFrame Time: 0.0333333\r\n";
  std::mt19937 random(7);
  const char* endings[] = {"\n", "\r\n", "\r", "\r\n\r\n", " \n"};
  for (std::size_t f = 0; f < frames; ++f) {
    for (int k = 0; k < 9; ++k) {
      if (k > 0) text += random() % 7 == 0 ? "\t" : " ";
      const int shape = static_cast<int>(random() % 8);
      const double value = (static_cast<double>(random()) / 4294967296.0 - 0.5) * 720.0;
      char buffer[64];
      if (shape == 0) {
        std::snprintf(buffer, sizeof buffer, "%.6e", value);  // fast_float's path
      } else if (shape == 1) {
        std::snprintf(buffer, sizeof buffer, "%.17g", value);
      } else {
        std::snprintf(buffer, sizeof buffer, "%.*f", shape - 2, value);
      }
      text += buffer;
    }
    text += endings[random() % 5];
  }
  return text;
}

class BvhStream : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("posec_bvh_stream_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".bvh");
  }
  void TearDown() override { std::filesystem::remove(path_); }

  void write(const std::string& text) const {
    std::ofstream(path_, std::ios::binary) << text;
  }
  // Reads the file with `head` bytes read up front, so the pieces break the text at head + k MiB.
  BvhDocument read_streamed(std::size_t head_bytes, BvhReadOptions options = {}) const {
    InputStream input(path_.string());
    std::string head;
    (void)input.read_more(head, head_bytes);
    return read_bvh(input, std::move(head), options, {});
  }

  std::filesystem::path path_;
};

void expect_same_clip(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.frames, b.frames);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.values[i]), std::bit_cast<std::uint64_t>(b.values[i])) << "value " << i;
  }
}

TEST_F(BvhStream, ReadsWhatTheWholeTextReadsWhereverThePiecesBreak) {
  const std::string text = long_bvh_text(30000);
  ASSERT_GT(text.size(), 2u << 20);
  write(text);
  const BvhDocument whole = read_bvh(text, path_.string(), {}, {});
  // The heads put piece boundaries everywhere within a line over the test's runs, and on the header.
  for (const std::size_t head : {std::size_t{1}, std::size_t{17}, std::size_t{100}, std::size_t{65536},
                                 std::size_t{65537}, std::size_t{1000003}}) {
    SCOPED_TRACE(head);
    const BvhDocument streamed = read_streamed(head);
    EXPECT_EQ(streamed.skeleton.joint_count(), whole.skeleton.joint_count());
    EXPECT_TRUE(streamed.clip.rate == whole.clip.rate);
    expect_same_clip(streamed.clip, whole.clip);
  }
}

TEST_F(BvhStream, SplitsNoCrlfInTwo) {
  // A CRLF whose CR is the last byte of a piece must count as one line break, or every line number
  // after it would be one too high.
  std::string text = long_bvh_text(4000);
  text += "1 2 3 4 5 6 7 8 x\r\n";
  write(text);
  Diagnostic expected;
  try {
    (void)read_bvh(text, path_.string(), {}, {});
  } catch (const InputError& e) {
    expected = e.diagnostics().front();
  }
  ASSERT_GT(expected.line, 4000u);
  std::size_t crlfs_tried = 0;
  for (std::size_t cr = text.find("\r\n", text.find("Frame Time")); cr != std::string::npos && crlfs_tried < 40;
       cr = text.find("\r\n", cr + 2)) {
    if (cr % 97 != 0 && crlfs_tried > 3) continue;  // a sample of the CRLFs, the first ones always
    ++crlfs_tried;
    SCOPED_TRACE(cr);
    try {
      (void)read_streamed(cr + 1);  // the piece ends just after the CR
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.diagnostics().front().to_string(), expected.to_string());
    }
  }
  EXPECT_GT(crlfs_tried, 10u);
}

// A sink that keeps every frame it is given.
struct CollectedFrames final : BvhFrameSink {
  std::size_t dofs = 0;
  Clip clip;
  void begin(const BvhDocument& document) override { dofs = document.clip.dof_count; }
  void frames(std::span<const double> values, std::size_t count) override {
    ASSERT_EQ(values.size(), count * dofs);
    clip.values.insert(clip.values.end(), values.begin(), values.end());
    clip.frames += count;
  }
};

TEST_F(BvhStream, GivesTheSinkEveryFrameAndHoldsNone) {
  const std::string text = long_bvh_text(30000);
  write(text);
  const BvhDocument whole = read_bvh(text, path_.string(), {}, {});
  CollectedFrames sink;
  InputStream input(path_.string());
  const BvhDocument streamed = read_bvh(input, {}, {}, {}, &sink);
  EXPECT_EQ(streamed.clip.frames, 0u);
  EXPECT_TRUE(streamed.clip.values.empty());
  expect_same_clip(sink.clip, whole.clip);
}

TEST_F(BvhStream, GivesTheSinkTheSameFramesFromPiecesParsedOnSeveralThreads) {
  // The sink takes each piece's own vector, in order; pieces of a few kilobytes, so that every
  // window read is split.
  const std::string text = long_bvh_text(30000);
  write(text);
  const BvhDocument whole = read_bvh(text, path_.string(), {}, {});
  for (const unsigned threads : {2U, 3U}) {
    CollectedFrames sink;
    BvhReadOptions options;
    options.threads = threads;
    options.piece_bytes = 3000;
    InputStream input(path_.string());
    (void)read_bvh(input, {}, options, {}, &sink);
    expect_same_clip(sink.clip, whole.clip);
  }
}

// A sink that says when its first frames came.
struct FirstFrames final : BvhFrameSink {
  CollectedFrames collected;
  std::mutex mutex;
  std::condition_variable came;
  void begin(const BvhDocument& document) override { collected.begin(document); }
  void frames(std::span<const double> values, std::size_t count) override {
    const std::lock_guard lock(mutex);
    collected.frames(values, count);
    came.notify_all();
  }
};

TEST(BvhPipe, ParsesTheMotionAsItArrives) {
  // The writer sends the header and a few hundred lines, waits for the sink to have frames, sends
  // as many lines again and waits for more frames, then sends the rest: a reader that waited for
  // a whole window (a megabyte) would have none until the writer gave up waiting.
  const std::string text = long_bvh_text(20000);
  const std::size_t motion = text.find("Frame Time:");
  const std::size_t stages[] = {text.find('\n', motion + 20000) + 1, text.find('\n', motion + 40000) + 1, text.size()};
  for (const unsigned threads : {1U, 2U}) {
    int ends[2];
    ASSERT_EQ(::pipe(ends), 0);
    InputStream input("/dev/fd/" + std::to_string(ends[0]));
    ::close(ends[0]);
    FirstFrames sink;
    int stages_in_time = 0;
    std::thread writer([&] {
      std::size_t done = 0;
      std::size_t had = 0;
      for (const std::size_t stage : stages) {
        for (; done < stage;) {
          const ssize_t n = ::write(ends[1], text.data() + done, stage - done);
          if (n <= 0) break;
          done += static_cast<std::size_t>(n);
        }
        if (stage == text.size()) break;
        std::unique_lock lock(sink.mutex);
        if (sink.came.wait_for(lock, std::chrono::seconds(20), [&] { return sink.collected.clip.frames > had; })) {
          ++stages_in_time;
        }
        had = sink.collected.clip.frames;
      }
      ::close(ends[1]);
    });
    BvhReadOptions options;
    options.threads = threads;
    (void)read_bvh(input, {}, options, {}, &sink);
    writer.join();
    EXPECT_EQ(stages_in_time, 2) << threads << " threads";
    expect_same_clip(sink.collected.clip, read_bvh(text, "take.bvh", {}, {}).clip);
  }
}

TEST_F(BvhStream, FindsAFrameCountThatLiesAfterTheLastPiece) {
  std::string text = long_bvh_text(20000);
  text.replace(text.find("Frames: 20000"), 13, "Frames: 19999");
  write(text);
  try {
    (void)read_streamed(65536);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.diagnostics().front().message.find("\"Frames: 19999\" but the file has 20000 motion lines"),
              std::string::npos)
        << e.diagnostics().front().message;
  }
}

// compile() with the BVH read ahead and its frames pulled a block at a time (as it runs long
// files), and with the clip read on the caller's thread and held whole, must write the same bytes,
// for every option that touches the streamed path.
std::string bytes_of(const std::filesystem::path& path) { return test::read_text(path); }

TEST_F(BvhStream, CompileWritesWhatTheWholeClipPathWrites) {
  std::vector<std::filesystem::path> inputs = {test::source_dir() / "samples/bvh/odd_forms.bvh"};
  for (const auto& file : test::bvh_data_files()) {
    if (file.filename() != "assimp_Boxing_Toes.bvh") inputs.push_back(file);  // its Frames: line lies
  }
  write(long_bvh_text(5000));
  inputs.push_back(path_);
  struct Variant {
    const char* name;
    std::string extension;
    void (*set)(CompileOptions&);
  };
  const Variant variants[] = {
      {"csv matrices", ".csv", [](CompileOptions&) {}},
      {"csv positions in mm at 17 digits", ".csv",
       [](CompileOptions& o) {
         o.write.csv.layout = CsvLayout::Positions;
         o.write.csv.precision = 17;
         o.write.length_unit = LengthUnit::Millimetre;
       }},
      {"glb", ".glb", [](CompileOptions&) {}},
      {"glb in mm, z up, named, 24 fps, one thread", ".glb",
       [](CompileOptions& o) {
         o.write.length_unit = LengthUnit::Millimetre;
         o.write.gltf.up = UpAxis::Z;
         o.write.clip_name = "take";
         o.clip.fps = 24.0;
         o.write.threads = 1;
       }},
      {"gltf with its .bin, keeping constants, no end sites", ".gltf",
       [](CompileOptions& o) {
         o.write.gltf.keep_constant = true;
         o.read.bvh.end_sites = false;
       }},
  };
  const auto out = std::filesystem::temp_directory_path() / ("posec_stream_compare_" + std::to_string(::getpid()));
  std::filesystem::create_directories(out);
  for (const auto& input : inputs) {
    for (const Variant& variant : variants) {
      SCOPED_TRACE(input.filename().string() + ": " + variant.name);
      CompileOptions options;
      options.skeleton_path = input.string();
      variant.set(options);
      options.write.output_path = (out / ("streamed" + variant.extension)).string();
      // compile() reads ahead only long files; here it does for every file, and then holds none.
      options.read.read_ahead_from_bytes = 0;
      if (options.write.threads == 1) options.write.threads = 2;
      compile(options);
      CompileOptions whole = options;
      whole.read.read_ahead_from_bytes = UINT64_MAX;
      whole.hold_whole = true;
      whole.write.output_path = (out / ("whole" + variant.extension)).string();
      compile(whole);
      std::string streamed = bytes_of(out / ("streamed" + variant.extension));
      if (variant.extension == ".gltf") {
        // Each .gltf names its own .bin; apart from that name, every byte must agree.
        const auto uri = streamed.find("\"streamed.bin\"");
        ASSERT_NE(uri, std::string::npos);
        streamed.replace(uri, 14, "\"whole.bin\"");
        ASSERT_TRUE(bytes_of(out / "streamed.bin") == bytes_of(out / "whole.bin"));
      }
      ASSERT_TRUE(streamed == bytes_of(out / ("whole" + variant.extension)));
    }
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace posec
