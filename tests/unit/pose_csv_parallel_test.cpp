// The pose CSV reader's rows parsed on several threads: the same values, rates, errors
// (file:line:col) and keep-going problems, in the same order, as on one, for the shipped samples,
// the malformed corpus, and made files whose faults and line breaks fall at the chunks' edges.
// Chunks are made small (PoseReadOptions::chunk_bytes) so that short texts are split too.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace {

using namespace posec;

struct ReadResult {
  std::vector<double> values;
  std::size_t frames = 0;
  double fps = 0.0;
  std::string error;
  std::vector<std::string> problems;
};

// Reads `text` as a file, a piece at a time, as the pipeline does; with `keep_going`, past bad rows.
ReadResult read(const test::ScratchDir& dir, const Skeleton& skeleton, const std::string& text, unsigned threads,
                std::size_t chunk_bytes, bool keep_going) {
  ReadResult result;
  ProblemList problems;
  PoseReadOptions options;
  options.threads = threads;
  options.chunk_bytes = chunk_bytes;
  if (keep_going) options.keep_going = &problems;
  try {
    InputStream input(dir.write("take.pose.csv", text));
    std::string head;
    (void)input.read_more(head, 64);
    const auto stream = open_pose_csv_stream(input, std::move(head), skeleton, options, Warnings{});
    const Clip clip = read_all(*stream, skeleton.dof_count());
    result.values.assign(clip.values.begin(), clip.values.end());
    result.frames = clip.frame_count();
    result.fps = clip.rate.fps();
  } catch (const InputError& e) {
    for (const Diagnostic& d : e.diagnostics()) result.error += d.to_string() + "\n";
  }
  for (const Diagnostic& d : problems.kept()) result.problems.push_back(d.to_string());
  return result;
}

void expect_same(const ReadResult& serial, const ReadResult& parallel, const std::string& what) {
  EXPECT_EQ(parallel.error, serial.error) << what;
  EXPECT_EQ(parallel.problems, serial.problems) << what;
  EXPECT_EQ(parallel.frames, serial.frames) << what;
  EXPECT_EQ(parallel.fps, serial.fps) << what;
  test::expect_same_bits(parallel.values, serial.values, what);
}

// Serial against 2, 3 and 7 threads, with chunks of a few lines and of a few hundred bytes, failing
// and going on.
void expect_same_for_any_threads(const Skeleton& skeleton, const std::string& text, const std::string& what) {
  const test::ScratchDir dir("pose-csv-parallel");
  for (const bool keep_going : {false, true}) {
    const ReadResult serial = read(dir, skeleton, text, 1, 0, keep_going);
    for (const unsigned threads : {2U, 3U, 7U}) {
      for (const std::size_t chunk : {std::size_t{30}, std::size_t{333}, std::size_t{4096}}) {
        expect_same(serial, read(dir, skeleton, text, threads, chunk, keep_going),
                    what + (keep_going ? " (keep going)" : "") + " on " + std::to_string(threads) +
                        " threads, chunks of " + std::to_string(chunk) + " bytes");
      }
    }
  }
}

Skeleton fixture_skeleton() {
  return read_skeleton_json(test::read_text(test::source_dir() / "tests" / "fixtures" / "pose" / "skeleton.json"),
                            "skeleton.json");
}

// A pose CSV of the fixture arm (shoulder x y z, elbow, wrist x y): a time column and `rows` rows,
// each line edited by `edit` before they are joined with `eol`.
std::string made_csv(std::size_t rows, const std::string& eol,
                     const std::function<void(std::vector<std::string>&)>& edit = {}) {
  std::vector<std::string> lines = {"time,shoulder.rx,shoulder.ry,shoulder.rz,elbow.angle,wrist.rx,wrist.ry"};
  for (std::size_t r = 0; r < rows; ++r) {
    const auto v = [&](int k) { return std::to_string(static_cast<double>((r * 7 + static_cast<std::size_t>(k) * 3) % 90) / 4.0); };
    lines.push_back(std::to_string(static_cast<double>(r) / 30.0) + "," + v(0) + "," + v(1) + "," + v(2) + "," +
                    v(3) + "," + v(4) + "," + v(5));
  }
  if (edit) edit(lines);
  std::string text;
  for (const std::string& line : lines) text += line + eol;
  return text;
}

TEST(PoseCsvParallel, SamplesReadTheSameOnAnyThreads) {
  for (const char* sample : {"arm/arm", "humanoid/walk", "showcase/sweep"}) {
    const std::filesystem::path folder = test::source_dir() / "samples" / std::filesystem::path(sample).parent_path();
    const std::string stem = std::filesystem::path(sample).filename().string();
    std::filesystem::path skeleton_path;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().string().ends_with(".skeleton.json")) skeleton_path = entry.path();
    }
    const Skeleton skeleton = read_skeleton_json(test::read_text(skeleton_path), skeleton_path.string());
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (!entry.path().string().ends_with(".pose.csv")) continue;
      expect_same_for_any_threads(skeleton, test::read_text(entry.path()), entry.path().filename().string());
    }
  }
}

TEST(PoseCsvParallel, MalformedFilesFailTheSameOnAnyThreads) {
  const Skeleton skeleton = fixture_skeleton();
  const auto folder = test::source_dir() / "tests" / "malformed" / "files";
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.path().string().ends_with(".pose.csv")) continue;
    ++files;
    expect_same_for_any_threads(skeleton, test::read_text(entry.path()), entry.path().filename().string());
  }
  EXPECT_GT(files, 10U);
}

TEST(PoseCsvParallel, FaultsAtEveryRowReportTheSerialReadersPlace) {
  const Skeleton skeleton = fixture_skeleton();
  // A bad number as the first and as the last field of each row in turn, and a short row.
  for (std::size_t bad = 1; bad <= 30; ++bad) {
    for (int fault = 0; fault < 3; ++fault) {
      const std::string text = made_csv(30, "\n", [&](std::vector<std::string>& lines) {
        std::string& line = lines[bad];
        if (fault == 0) line = "1.2.3" + line.substr(line.find(','));
        if (fault == 1) line = line.substr(0, line.rfind(',')) + ",x7";
        if (fault == 2) line = line.substr(0, line.rfind(','));
      });
      expect_same_for_any_threads(skeleton, text, "fault " + std::to_string(fault) + " on row " + std::to_string(bad));
    }
  }
  // Several bad rows, read on to the end: the same problems, in file order.
  expect_same_for_any_threads(skeleton, made_csv(60, "\n", [](std::vector<std::string>& lines) {
                                for (std::size_t i = 3; i < lines.size(); i += 7) lines[i] += ",99";
                              }),
                              "many bad rows");
  // Times that go back: found when every row is in, on the serial reader's line.
  expect_same_for_any_threads(skeleton, made_csv(40, "\n", [](std::vector<std::string>& lines) {
                                lines[25] = "0" + lines[25].substr(lines[25].find(','));
                              }),
                              "a time that goes back");
}

TEST(PoseCsvParallel, LineBreaksAtTheChunksEdges) {
  const Skeleton skeleton = fixture_skeleton();
  for (const std::string eol : {"\n", "\r\n"}) {
    const std::string name = eol == "\n" ? "LF" : "CRLF";
    expect_same_for_any_threads(skeleton, made_csv(50, eol), name);
    std::string unterminated = made_csv(50, eol);
    unterminated.resize(unterminated.size() - eol.size());
    expect_same_for_any_threads(skeleton, unterminated, name + ", last line unterminated");
    expect_same_for_any_threads(skeleton, made_csv(50, eol, [](std::vector<std::string>& lines) {
                                  lines[10] = "";
                                  lines[11] = "   \t";
                                  lines.push_back("");
                                  lines.push_back("");
                                }),
                                name + ", blank lines");
  }
}

}  // namespace
