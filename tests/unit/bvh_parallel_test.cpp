// The BVH reader's motion parsed on several threads: the same values, frame counts, warnings and
// errors (file:line:col, and the order of a keep-going read's problems) as on one, for every real
// file, every malformed one, and made files whose faults fall at the pieces' edges. Pieces are
// made small (BvhReadOptions::piece_bytes) so that short texts are split too.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/bvh.hpp"
#include "unit/test_support.hpp"

namespace {

using namespace posec;

// What one read gives: the values and frame count, or the error, and the warnings.
struct ReadResult {
  std::vector<double> values;
  std::size_t frames = 0;
  std::string error;
  std::vector<std::string> problems;
  std::vector<std::string> warnings;
};

ReadResult read(const std::string& text, unsigned threads, std::size_t piece_bytes, bool keep_going = false,
                bool trust = false) {
  ReadResult result;
  ProblemList problems;
  BvhReadOptions options;
  options.threads = threads;
  options.piece_bytes = piece_bytes;
  options.trust_frame_data = trust;
  if (keep_going) options.keep_going = &problems;
  Warnings warnings;
  warnings.context = &result.warnings;
  warnings.sink = [](void* context, const std::string& w) { static_cast<std::vector<std::string>*>(context)->push_back(w); };
  try {
    const BvhDocument document = read_bvh(text, "take.bvh", options, warnings);
    result.values.assign(document.clip.values.begin(), document.clip.values.end());
    result.frames = document.clip.frame_count();
  } catch (const InputError& e) {
    for (const Diagnostic& d : e.diagnostics()) result.error += d.to_string() + "\n";
  }
  for (const Diagnostic& d : problems.kept()) result.problems.push_back(d.to_string());
  return result;
}

void expect_same(const ReadResult& serial, const ReadResult& parallel, const std::string& what) {
  EXPECT_EQ(parallel.error, serial.error) << what;
  EXPECT_EQ(parallel.problems, serial.problems) << what;
  EXPECT_EQ(parallel.warnings, serial.warnings) << what;
  EXPECT_EQ(parallel.frames, serial.frames) << what;
  test::expect_same_bits(parallel.values, serial.values, what);  // NaN cannot occur: the reader refuses it
}

// Serial against 2, 3 and 7 threads, with pieces of a few lines and of a few hundred bytes.
void expect_same_for_any_threads(const std::string& text, const std::string& what, bool keep_going = false,
                                 bool trust = false) {
  const ReadResult serial = read(text, 1, 0, keep_going, trust);
  for (const unsigned threads : {2U, 3U, 7U}) {
    for (const std::size_t piece : {std::size_t{40}, std::size_t{333}, std::size_t{4096}}) {
      expect_same(serial, read(text, threads, piece, keep_going, trust),
                  what + " on " + std::to_string(threads) + " threads, pieces of " + std::to_string(piece) + " bytes");
    }
  }
}

// A two-joint BVH with `frames` motion lines of 9 numbers each (line break `eol`), declaring
// `declared` frames; `edit` may change the motion lines first.
std::string made_bvh(std::size_t frames, std::size_t declared, const std::string& eol = "\n",
                     const std::function<void(std::vector<std::string>&)>& edit = nullptr) {
  std::vector<std::string> lines;
  for (std::size_t f = 0; f < frames; ++f) {
    std::string line;
    for (int c = 0; c < 9; ++c) {
      line += (c == 0 ? "" : " ") + std::to_string(std::sin(0.1 * static_cast<double>(f) + c) * 45.0);
    }
    lines.push_back(line);
  }
  if (edit) edit(lines);
  std::string text = "HIERARCHY" + eol + "ROOT hip" + eol + "{" + eol + "  OFFSET 0 0 0" + eol +
                     "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" + eol +
                     "  JOINT knee" + eol + "  {" + eol + "    OFFSET 0 -40 0" + eol + "    CHANNELS 3 Zrotation Xrotation Yrotation" +
                     eol + "    End Site" + eol + "    {" + eol + "      OFFSET 0 -40 0" + eol + "    }" + eol + "  }" + eol + "}" +
                     eol + "MOTION" + eol + "Frames: " + std::to_string(declared) + eol + "Frame Time: 0.0333333" + eol;
  for (std::size_t i = 0; i < lines.size(); ++i) text += lines[i] + (i + 1 < lines.size() || !eol.empty() ? eol : "");
  return text;
}

TEST(BvhParallel, RealFilesReadTheSameOnAnyThreads) {
  const auto files = test::bvh_data_files();
  if (files.empty()) GTEST_SKIP() << "no BVH data folder (set POSEC_TEST_DATA)";
  for (const auto& file : files) {
    const std::string text = test::read_text(file);
    const ReadResult serial = read(text, 1, 0, false, true);
    for (const unsigned threads : {2U, 3U}) {
      expect_same(serial, read(text, threads, 4096, false, true), file.filename().string());
    }
    expect_same(read(text, 1, 0), read(text, 2, 1000), file.filename().string() + " (Frames: checked)");
  }
}

TEST(BvhParallel, MalformedFilesFailTheSameOnAnyThreads) {
  const auto folder = test::source_dir() / "tests" / "malformed" / "files";
  std::size_t read_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".bvh") continue;
    ++read_files;
    const std::string text = test::read_text(entry.path());
    expect_same_for_any_threads(text, entry.path().filename().string());
    expect_same_for_any_threads(text, entry.path().filename().string() + " (keep going)", true);
  }
  EXPECT_GT(read_files, 20U);
}

TEST(BvhParallel, FaultsAtEveryLineReportTheSerialReadersPlace) {
  // A bad token as the first and as the last number of each line in turn: whichever piece it
  // falls in, at its start or its end, the error names the line and column the serial reader does.
  for (std::size_t bad = 0; bad < 40; ++bad) {
    for (const bool first : {true, false}) {
      const std::string text = made_bvh(40, 40, "\n", [&](std::vector<std::string>& lines) {
        std::string& line = lines[bad];
        if (first) {
          line = "1.2.3" + line.substr(line.find(' '));
        } else {
          line = line.substr(0, line.rfind(' ')) + " x7";
        }
      });
      expect_same_for_any_threads(text, "bad number on line " + std::to_string(bad) + (first ? " (first)" : " (last)"));
    }
  }
  // Several bad lines, read on to the end: the same problems, in file order.
  const std::string many = made_bvh(60, 60, "\n", [](std::vector<std::string>& lines) {
    for (std::size_t i = 3; i < lines.size(); i += 7) lines[i] += " 99";
  });
  expect_same_for_any_threads(many, "many bad lines", true);
}

TEST(BvhParallel, LineBreaksAndFrameCountsAtThePiecesEdges) {
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    const std::string name = eol == "\n" ? "LF" : eol == "\r\n" ? "CRLF" : "CR";
    expect_same_for_any_threads(made_bvh(50, 50, eol), name);
    // The last line without a line break.
    std::string unterminated = made_bvh(50, 50, eol);
    unterminated.resize(unterminated.size() - eol.size());
    expect_same_for_any_threads(unterminated, name + ", last line unterminated");
    // Blank lines among the motion, and at its end.
    expect_same_for_any_threads(made_bvh(50, 50, eol, [&](std::vector<std::string>& lines) {
                                  lines[10] = "";
                                  lines[11] = "   \t";
                                  lines.push_back("");
                                }),
                                name + ", blank lines");
  }
  // Lone CRs among LF line breaks: pieces hold more lines than line feeds, so more rows than the
  // room counted for them.
  expect_same_for_any_threads(made_bvh(50, 50, "\n", [](std::vector<std::string>& lines) {
                                for (std::size_t i = 3; i + 1 < lines.size(); i += 5) {
                                  lines[i] += "\r" + lines[i + 1];
                                  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i) + 1);
                                }
                              }),
                              "LF with lone CRs");
  // More lines than declared: the first extra line, wherever its piece; fewer: the Frames: line.
  for (const std::size_t declared : {std::size_t{1}, std::size_t{17}, std::size_t{49}, std::size_t{51}, std::size_t{80}}) {
    expect_same_for_any_threads(made_bvh(50, declared), "Frames: " + std::to_string(declared));
    expect_same_for_any_threads(made_bvh(50, declared), "Frames: " + std::to_string(declared) + " (keep going)", true);
    expect_same_for_any_threads(made_bvh(50, declared), "Frames: " + std::to_string(declared) + " (trusted)", false, true);
  }
}

}  // namespace
