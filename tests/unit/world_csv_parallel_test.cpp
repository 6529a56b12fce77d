// The world CSV reader's rows parsed on several threads: the same series, or the same error
// (file:line:col), as on one, for files long enough to be split (a few megabytes) whose faults
// fall at the chunks' edges and in between.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/world_csv.hpp"

namespace {

using namespace posec;

constexpr std::size_t kJoints = 5;

// A positions CSV of `frames` frames of kJoints joints, each line edited by `edit` (given the line's
// index, 0 the header) before the lines are joined.
std::string made_csv(std::size_t frames, const std::function<void(std::size_t, std::string&)>& edit = {}) {
  std::string text;
  std::size_t index = 0;
  auto add = [&](std::string line) {
    if (edit) edit(index, line);
    ++index;
    text += line + "\n";
  };
  add("frame,time,joint,x,y,z");
  char buffer[160];
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t j = 0; j < kJoints; ++j) {
      std::snprintf(buffer, sizeof buffer, "%zu,%.6f,joint%zu,%.9f,%.9f,%.9f", f, static_cast<double>(f) / 120.0, j,
                    0.001 * static_cast<double>(f * 7 + j), -0.5 + 1e-4 * static_cast<double>(j), 3.25);
      add(buffer);
    }
  }
  return text;
}

std::string outcome(const std::string& text, unsigned threads) {
  try {
    const WorldSeries series = read_world_csv(text, "take.csv", threads);
    std::string out = std::to_string(series.frames) + " frames;";
    for (const std::string& joint : series.joints) out += joint + ",";
    for (const double t : series.times) out += std::to_string(t) + ",";
    for (const Affine& m : series.world) {
      for (const double v : m.m) out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    return out;
  } catch (const InputError& e) {
    std::string out = "error: ";
    for (const Diagnostic& d : e.diagnostics()) out += d.to_string() + "\n";
    return out;
  }
}

void expect_same_on(std::initializer_list<unsigned> thread_counts, const std::string& text, const std::string& what) {
  const std::string serial = outcome(text, 1);
  for (const unsigned threads : thread_counts) EXPECT_EQ(outcome(text, threads), serial) << what << " on " << threads << " threads";
}

// Lines of made_csv(kFrames) that start a chunk or end one, and some between.
constexpr std::size_t kFrames = 8000;  // about 2.3 MB: chunks of 1 MiB
std::vector<std::size_t> lines_at_edges() {
  const std::string text = made_csv(kFrames);
  std::vector<std::size_t> lines = {1, 777, 5 * kFrames};
  for (std::size_t edge = std::size_t{1} << 20; edge < text.size(); edge += std::size_t{1} << 20) {
    // The line the chunk's end falls in (it ends the chunk) and the line after (it starts the next).
    std::size_t line = 0;
    for (std::size_t i = 0; i < edge; ++i) line += text[i] == '\n' ? 1 : 0;
    lines.push_back(line);
    lines.push_back(line + 1);
  }
  return lines;
}

TEST(WorldCsvParallel, ALongFileReadsTheSameOnAnyThreads) {
  expect_same_on({2, 3}, made_csv(kFrames), "a clean file");
  std::string crlf;
  for (const char c : made_csv(kFrames)) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  expect_same_on({3}, crlf, "CRLF");
  std::string unterminated = made_csv(kFrames);
  unterminated.pop_back();
  expect_same_on({3}, unterminated, "the last line unterminated");
}

TEST(WorldCsvParallel, FaultsAtTheChunksEdgesReportTheSerialReadersPlace) {
  const std::vector<std::function<void(std::string&)>> faults = {
      [](std::string& line) { line = "x" + line; },                          // a bad frame number
      [](std::string& line) { line += ",7"; },                               // a field too many
      [](std::string& line) { line = line.substr(0, line.rfind(',')); },     // a field too few
      [](std::string& line) { line.insert(line.rfind(',') + 1, "1e999"); },  // out of range
      [](std::string& line) { line.insert(line.find(',') + 1, "9"); },       // a time that differs
      [](std::string& line) { line = ""; },                                  // a blank line (a joint missing)
      [](std::string& line) { line.replace(line.find("joint"), 5, "\"joint\""); },  // quoted: read serially
      [](std::string& line) { line.replace(line.find("joint"), 5, "\"jo"); },       // unterminated quote
  };
  for (const std::size_t at : lines_at_edges()) {
    for (std::size_t k = 0; k < faults.size(); ++k) {
      const std::string text = made_csv(kFrames, [&](std::size_t index, std::string& line) {
        if (index == at) faults[k](line);
      });
      expect_same_on({3}, text, "fault " + std::to_string(k) + " on line " + std::to_string(at + 1));
    }
  }
}

}  // namespace
