// Pose readers: the odd-but-valid forms they accept and the errors they give, with locations.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fast_float/fast_float.h>

#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {
namespace {


Skeleton arm() {
  return read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
    {"name": "shoulder", "type": "ball", "rotation": "quaternion"},
    {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "x", "rest": {"angle": 10}},
    {"name": "reach", "parent": "elbow", "type": "prismatic", "axis": "y"},
    {"name": "squash", "parent": "reach", "type": "volume", "axis": "y"}]})",
                            "arm.json");
}

std::vector<std::string> captured;
void capture(void*, const std::string& message) { captured.push_back(message); }
Warnings capturing() {
  captured.clear();
  return Warnings{&capture, nullptr};
}

Diagnostic failure(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.diagnostics().front();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

// Φ: shoulder.qx qy qz qw, elbow.angle, reach.t, squash.s
TEST(PoseCsv, HeaderSubsetEmptyCellsAndRest) {
  const Clip clip = read_pose_csv("elbow.angle,reach.t\n90,\n,0.5\n", "p.csv", arm(), {}, {});
  ASSERT_EQ(clip.frame_count(), 2u);
  ASSERT_EQ(clip.dof_count, 7u);
  EXPECT_EQ(clip.frame(0)[4], 90.0);
  EXPECT_DOUBLE_EQ(clip.frame(0)[5], 0.0);          // empty cell: rest
  EXPECT_EQ(clip.frame(1)[4], 10.0);    // rest value from the skeleton
  EXPECT_DOUBLE_EQ(clip.frame(1)[5], 0.5);
  EXPECT_DOUBLE_EQ(clip.frame(1)[3], 1.0);          // identity quaternion
  EXPECT_DOUBLE_EQ(clip.frame(1)[6], 1.0);          // volume rest 1
  EXPECT_DOUBLE_EQ(clip.rate.fps(), 30.0);
}

TEST(PoseCsv, CrlfBlankLinesSpacesAndNumberForms) {
  const Clip clip = read_pose_csv("\r\n elbow.angle , reach.t\r\n\r\n1e1, -0\r\n  .5,+2\r\n\n", "p.csv",
                                  arm(), {}, {});
  ASSERT_EQ(clip.frame_count(), 2u);
  EXPECT_EQ(clip.frame(0)[4], 10.0);
  EXPECT_EQ(clip.frame(1)[4], 0.5);
  EXPECT_DOUBLE_EQ(clip.frame(1)[5], 2.0);
}

TEST(PoseCsv, EveryNumberFormReadsAsFastFloatReadsIt) {
  // Plain decimals of 1 to 22 digits (the reader's own path takes up to 19 that fit 2^53), with
  // signs, leading zeros, exponents and blanks around them: each value the bits fast_float gives.
  std::mt19937_64 random(11);
  std::string text = "elbow.angle,reach.t\n";
  std::vector<double> expected;
  for (int row = 0; row < 20000; ++row) {
    std::string cells[2];
    for (std::string& cell : cells) {
      const int digits = 1 + static_cast<int>(random() % 22);
      std::string number;
      for (int d = 0; d < digits; ++d) number += static_cast<char>('0' + random() % 10);
      const auto point = static_cast<int>(random() % static_cast<std::uint64_t>(digits + 1));
      if (point > 0 && point < digits) number.insert(static_cast<std::size_t>(point), ".");
      if (random() % 8 == 0) number += "e" + std::to_string(static_cast<int>(random() % 40) - 20);
      const std::uint64_t sign = random() % 3;
      double value = 0.0;
      fast_float::from_chars(number.data(), number.data() + number.size(), value);
      expected.push_back(sign == 1 ? -value : value);
      cell = (sign == 1 ? "-" : sign == 2 ? "+" : "") + number;
      if (random() % 4 == 0) cell = " " + cell + "\t";
    }
    text += cells[0] + "," + cells[1] + "\n";
  }
  const Clip clip = read_pose_csv(text, "p.csv", arm(), {}, {});
  ASSERT_EQ(clip.frame_count(), expected.size() / 2);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(clip.frame(f)[4]), std::bit_cast<std::uint64_t>(expected[2 * f])) << f;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(clip.frame(f)[5]), std::bit_cast<std::uint64_t>(expected[2 * f + 1])) << f;
  }
}

TEST(PoseCsv, QuotedHeaderNames) {
  const Clip clip = read_pose_csv("\"elbow.angle\",\"reach.t\"\n1,2\n", "p.csv", arm(), {}, {});
  EXPECT_DOUBLE_EQ(clip.frame(0)[5], 2.0);
}

TEST(PoseCsv, TimeColumnSetsFps) {
  Clip clip = read_pose_csv("time,reach.t\n0,1\n0.0416666667,2\n0.0833333333,3\n", "p.csv", arm(),
                            {}, {});
  EXPECT_EQ(clip.rate.fps(), 24.0);  // snapped: 1/spacing is within 1e-4 of 24
  clip = read_pose_csv("time,reach.t\n1,1\n1.4,2\n", "p.csv", arm(), {}, {});
  EXPECT_DOUBLE_EQ(clip.rate.fps(), 2.5);
  PoseReadOptions options;
  options.fps_override = 60.0;
  clip = read_pose_csv("time,reach.t\n0,1\n0.5,2\n", "p.csv", arm(), options, {});
  EXPECT_EQ(clip.rate.fps(), 60.0);
}

TEST(PoseCsv, FrameColumnMustBeConsecutive) {
  EXPECT_EQ(read_pose_csv("frame,reach.t\n1,1\n2,2\n", "p.csv", arm(), {}, {}).frame_count(), 2u);
  const Diagnostic d = failure([] {
    (void)read_pose_csv("frame,reach.t\n0,1\n2,2\n", "p.csv", arm(), {}, {});
  });
  EXPECT_EQ(d.line, 3u);
  EXPECT_NE(d.message.find("consecutive"), std::string::npos) << d.message;
}

TEST(PoseCsv, UnevenTimesAreAnError) {
  const Diagnostic d = failure([] {
    (void)read_pose_csv("time,reach.t\n0,1\n0.1,2\n0.3,3\n0.4,4\n", "p.csv", arm(), {}, {});
  });
  EXPECT_EQ(d.line, 3u);
  EXPECT_NE(d.message.find("evenly spaced"), std::string::npos) << d.message;
}

TEST(PoseCsv, ErrorsCarryLineAndColumn) {
  struct Case {
    const char* text;
    std::size_t line;
    std::size_t column;
    const char* message;
  };
  const Case cases[] = {
      {"elbow.angle,reach.t\n1,2\n3,nan\n", 3, 3, "\"nan\" is not a finite number"},
      {"elbow.angle,reach.t\n1,2\n3,inf\n", 3, 3, "\"inf\" is not a finite number"},
      {"elbow.angle,reach.t\n1,2,3\n", 2, 1, "expected 2 fields as in the header, got 3"},
      {"elbow.angle,reach.t\n1\n", 2, 1, "expected 2 fields as in the header, got 1"},
      {"elbow.angle,reach.x\n1,2\n", 1, 13, "unknown DoF \"reach.x\" (did you mean \"reach.t\"?)"},
      {"elbow.angle,elbow.angle\n1,2\n", 1, 13, "DoF \"elbow.angle\" is listed twice"},
      {"elbow.angle,,reach.t\n1,2,3\n", 1, 13, "empty column name"},
      {"elbow.angle\n1e999\n", 2, 1, "out of range"},
      {"elbow.angle\n0x10\n", 2, 1, "expected a number, got \"0x10\""},
      {"elbow.angle\n", 1, 1, "no frames after the header"},
      {"\"elbow.angle\n1\n", 1, 1, "unterminated quoted field"},
      {"squash.s\n1\n0\n", 3, 1, "squash.s = 0 in frame 1: a volume joint's scale must be > 0"},
      {"shoulder.qx,shoulder.qw\n0,1\n0,0\n", 3, 1, "is zero in frame 1"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Diagnostic d = failure([&] { (void)read_pose_csv(c.text, "p.csv", arm(), {}, {}); });
    EXPECT_EQ(d.file, "p.csv");
    EXPECT_EQ(d.line, c.line);
    EXPECT_EQ(d.column, c.column);
    EXPECT_NE(d.message.find(c.message), std::string::npos) << d.message;
  }
  EXPECT_NE(failure([] { (void)read_pose_csv("", "p.csv", arm(), {}, {}); }).message.find("empty"),
            std::string::npos);
}

TEST(PoseQuaternion, NormalisedWithOneWarningPerFile) {
  const Clip clip = read_pose_csv("shoulder.qz,shoulder.qw\n0,2\n0,3\n0.6,0.8\n", "p.csv", arm(), {},
                                  capturing());
  EXPECT_DOUBLE_EQ(clip.frame(0)[3], 1.0);
  EXPECT_DOUBLE_EQ(clip.frame(1)[3], 1.0);
  EXPECT_DOUBLE_EQ(clip.frame(2)[2], 0.6);
  ASSERT_EQ(captured.size(), 1u);
  EXPECT_NE(captured[0].find("shoulder.q[xyzw] has length 2 in frame 0"), std::string::npos)
      << captured[0];
  // Within 1e-3 of unit length: normalised silently.
  (void)read_pose_csv("shoulder.qw\n1.0005\n", "p.csv", arm(), {}, capturing());
  EXPECT_TRUE(captured.empty());
}

TEST(PoseJson, ObjectAndDenseRowsAgree) {
  const Clip objects = read_pose_json(
      R"({"format": "posec-pose", "version": 1, "fps": 24,
          "frames": [{"elbow.angle": 90, "reach.t": 0.25}, {"reach.t": 1}]})",
      "p.json", arm(), {}, {});
  const Clip dense = read_pose_json(
      R"({"format": "posec-pose", "version": 1, "fps": 24, "dofs": ["reach.t", "elbow.angle"],
          "frames": [[0.25, 90], [1, 10]]})",
      "p.json", arm(), {}, {});
  EXPECT_EQ(objects.values, dense.values);
  EXPECT_EQ(objects.rate.fps(), 24.0);
  EXPECT_EQ(objects.frame(1)[4], 10.0);
}

TEST(PoseJson, EveryNumberFormReadsAsFastFloatReadsIt) {
  // JSON numbers of 1 to 22 digits (the reader's own path takes up to 19 that fit 2^53), with
  // signs, fractions and exponents: each value the bits fast_float gives.
  std::mt19937_64 random(12);
  std::string text = R"({"format": "posec-pose", "version": 1, "dofs": ["elbow.angle", "reach.t"], "frames": [)";
  std::vector<double> expected;
  for (int row = 0; row < 20000; ++row) {
    text += row == 0 ? "[" : ", [";
    for (int cell = 0; cell < 2; ++cell) {
      const int digits = 1 + static_cast<int>(random() % 22);
      std::string number(1, static_cast<char>('1' + random() % 9));
      for (int d = 1; d < digits; ++d) number += static_cast<char>('0' + random() % 10);
      if (random() % 3 == 0) number = "0." + number;  // a leading zero, as JSON allows it
      const auto point = static_cast<std::size_t>(random() % number.size());
      if (number.find('.') == std::string::npos && point > 0) number.insert(point, ".");
      if (random() % 8 == 0) number += "e" + std::to_string(static_cast<int>(random() % 40) - 20);
      if (random() % 2 == 0) number = "-" + number;
      double value = 0.0;
      fast_float::from_chars(number.data(), number.data() + number.size(), value);
      expected.push_back(value);
      text += (cell == 0 ? "" : ", ") + number;
    }
    text += "]";
  }
  text += "]}";
  const Clip clip = read_pose_json(text, "p.json", arm(), {}, {});
  ASSERT_EQ(clip.frame_count(), expected.size() / 2);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(clip.frame(f)[4]), std::bit_cast<std::uint64_t>(expected[2 * f])) << f;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(clip.frame(f)[5]), std::bit_cast<std::uint64_t>(expected[2 * f + 1])) << f;
  }
}

TEST(PoseJson, RadiansByFileUnits) {
  const Clip clip = read_pose_json(
      R"({"format": "posec-pose", "version": 1, "units": {"angle": "rad"},
          "frames": [{"elbow.angle": 1.5}, {}]})",
      "p.json", arm(), {}, {});
  EXPECT_DOUBLE_EQ(clip.frame(0)[4], 1.5 * 180.0 / std::numbers::pi);  // in the skeleton's degrees
  EXPECT_EQ(clip.frame(1)[4], 10.0);  // rest, exactly, whatever the file's unit
}

TEST(PoseJson, ErrorsNameThePointer) {
  struct Case {
    const char* text;
    const char* pointer;
    const char* message;
  };
  const Case cases[] = {
      {R"({"format": "posec-pose", "version": 1, "frames": [{"elbow.angel": 1}]})",
       "/frames/0/elbow.angel", "unknown DoF \"elbow.angel\" (did you mean \"elbow.angle\"?)"},
      {R"({"format": "posec-pose", "version": 1, "frames": [{"reach.t": 1e999}]})", "",
       "out of range"},
      {R"({"format": "posec-pose", "version": 1, "frames": [{"shoulder.qw": 0}]})", "/frames/0",
       "is zero in frame 0"},
      {R"({"format": "posec-pose", "version": 1, "frames": [{"reach.t": 1, "reach.t": 2}]})",
       "/frames/0/reach.t", "duplicate key"},
      {R"({"format": "posec-pose", "version": 1, "fps": 30, "fps": 60, "frames": [{}]})", "/fps",
       "duplicate key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Diagnostic d = failure([&] { (void)read_pose_json(c.text, "p.json", arm(), {}, {}); });
    if (*c.pointer != '\0') {
      EXPECT_TRUE(d.has_pointer);
      EXPECT_EQ(d.pointer, c.pointer);
    }
    EXPECT_NE(d.message.find(c.message), std::string::npos) << d.message;
  }
}

TEST(PoseFormat, DetectedByNameThenContent) {
  EXPECT_EQ(detect_pose_format("a.json", "x"), PoseFormat::Json);
  EXPECT_EQ(detect_pose_format("a.csv", "{"), PoseFormat::Csv);
  EXPECT_EQ(detect_pose_format("-", "  \n{\"format\""), PoseFormat::Json);
  EXPECT_EQ(detect_pose_format("-", "elbow.angle\n1\n"), PoseFormat::Csv);
}

}  // namespace
}  // namespace posec
