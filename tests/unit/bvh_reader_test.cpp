// BVH reader: odd-but-valid forms, the conventions (channel order, position modes, End Sites), and
// every error with its line and column.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>
#include <numbers>

#include "posec/formats/bvh.hpp"
#include "posec/model/fk.hpp"

namespace posec {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const char* kTwoJoints =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 1 2 3\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Spine\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.04\n"
    "10 20 30 0 0 0 90 0 0\n"
    "0 0 0 0 0 0 0 0 0\n";

BvhDocument read(std::string_view text, BvhReadOptions options = {}) {
  return read_bvh(text, "t.bvh", options, {});
}

Diagnostic failure(std::string_view text, BvhReadOptions options = {}) {
  try {
    (void)read(text, options);
  } catch (const InputError& e) {
    return e.diagnostics().front();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

std::vector<Affine> world(const BvhDocument& doc, std::size_t frame) {
  std::vector<Affine> w(doc.skeleton.joint_count());
  evaluate_pose(doc.skeleton, doc.clip.frame(frame), w);
  return w;
}

TEST(BvhReader, ReadsJointsChannelsAndMotion) {
  const BvhDocument doc = read(kTwoJoints);
  ASSERT_EQ(doc.skeleton.joint_count(), 3u);
  EXPECT_EQ(doc.skeleton.joints()[2].name, "Spine_end");
  EXPECT_EQ(doc.skeleton.joints()[2].parent, 1);
  EXPECT_EQ(doc.clip.frame_count(), 2u);
  EXPECT_DOUBLE_EQ(doc.clip.rate.fps(), 25.0);
  EXPECT_EQ(doc.euler_order, "zxy");
  EXPECT_EQ(doc.skeleton.dofs()[0].full_name, "Hips.tx");
  EXPECT_EQ(doc.skeleton.dofs()[3].full_name, "Hips.rz");
  EXPECT_DOUBLE_EQ(doc.clip.frame(0)[0], 10.0);           // positions stay lengths
  EXPECT_EQ(doc.clip.frame(0)[6], 90.0);   // rotations stay in the file's degrees
  EXPECT_EQ(doc.skeleton.length_unit(), LengthUnit::Centimetre);
}

// Motion numbers come out as the nearest double to the decimal written, whatever their shape:
// plain decimals of every length (the reader's own fast path), and those it leaves to fast_float
// (exponents, a plus sign, more digits than 2^53 holds), checked against the C library's strtod.
TEST(BvhReader, MotionNumbersAreTheNearestDoubles) {
  std::mt19937_64 rng(42);
  auto digits = [&](std::size_t count) {
    std::string text;
    for (std::size_t i = 0; i < count; ++i) text += static_cast<char>('0' + rng() % 10);
    return text;
  };
  std::vector<std::string> tokens = {"0", "-0", "0.0", "-0.000", "9007199254740992", "9007199254740993",
                                     "900719925474099.3", "1.5e3", "+3.25", "-2.5E-3", "123456789012345678901",
                                     "0.0000000000000000000001", "1.00000000000000000000001", "00012.50"};
  while (tokens.size() < 30000) {
    std::string token = rng() % 2 ? "-" : "";
    token += digits(1 + rng() % 10);
    if (rng() % 4 != 0) token += "." + digits(1 + rng() % 22);
    tokens.push_back(token);
  }
  std::string text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
                     " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: " +
                     std::to_string(tokens.size() / 3) + "\nFrame Time: 0.04\n";
  for (std::size_t i = 0; i < tokens.size(); ++i) text += tokens[i] + (i % 3 == 2 ? (i % 2 ? "\r\n" : "\n") : (i % 5 ? " " : "\t "));
  const BvhDocument doc = read(text);
  ASSERT_EQ(doc.skeleton.dofs()[0].full_name, "Hips.tx");
  ASSERT_EQ(doc.clip.values.size(), tokens.size());
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const double expected = std::strtod(tokens[i].c_str(), nullptr);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(doc.clip.values[i]), std::bit_cast<std::uint64_t>(expected))
        << tokens[i];
  }
}

// The plain-decimal path reads a text that ends with a line break without checking for its end
// (the break stops every scan), and one that does not with the checks. Each last line reads the
// same both ways, and a short or malformed last line is the same error.
// ("5." is a number, as fast_float reads it.)
TEST(BvhReader, LastMotionLineReadsTheSameWithOrWithoutALineBreak) {
  const std::string head = std::string(kTwoJoints).substr(0, std::string(kTwoJoints).find("10 20 30"));
  const char* const endings[] = {"", "\n", "\r\n", "\r", " ", "\t \n", "  "};
  const std::string lines[] = {"10 20 30 0 0 0 90 0 0\n-1.5 2 -0.25 0 0 0 0 1 2",
                               "10 20 30 0 0 0 90 0 0\r1 2 3 4 5 6 7 8 9.75",
                               "10 20 30 0 0 0 90 0 0\n+1 2e1 3 4 5 6 7 8 -0"};
  for (const std::string& motion : lines) {
    const FrameValues expected = read(head + motion + "\n").clip.values;
    for (const char* ending : endings) {
      SCOPED_TRACE(motion + "|" + ending);
      const FrameValues values = read(head + motion + ending).clip.values;
      ASSERT_EQ(values.size(), expected.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(values[i]), std::bit_cast<std::uint64_t>(expected[i])) << i;
      }
    }
  }
  const std::string first = "10 20 30 0 0 0 90 0 0\n";
  for (const char* ending : {"", "\n", "\r\n", " "}) {
    SCOPED_TRACE(std::string("ending '") + ending + "'");
    const Diagnostic short_line = failure(head + first + "0 0 0 0 0 0 0 0" + ending);
    EXPECT_EQ(short_line.line, 20);
    EXPECT_EQ(short_line.column, std::string(ending) == " " ? 17 : 16);  // the end of the line's blanks
    const Diagnostic sign_only = failure(head + first + "0 0 0 0 0 0 0 0 -" + ending);
    EXPECT_EQ(sign_only.column, 17);
    EXPECT_NE(sign_only.message.find("expected a number, got \"-\""), std::string::npos) << sign_only.message;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(read(head + first + "0 0 0 0 0 0 0 0 5." + ending).clip.values.back()),
              std::bit_cast<std::uint64_t>(5.0));
  }
}

TEST(BvhReader, PositionsReplaceOffsetByDefaultAndAddOnRequest) {
  // Frame 0: root position (10, 20, 30); Spine rotated 90° about Z: its child (0, 5, 0) goes to
  // (−5, 0, 0) in the root's frame.
  const auto replaced = world(read(kTwoJoints), 0);
  EXPECT_NEAR(replaced[0](0, 3), 10.0, 1e-12);
  EXPECT_NEAR(replaced[0](1, 3), 20.0, 1e-12);
  EXPECT_NEAR(replaced[0](2, 3), 30.0, 1e-12);
  EXPECT_NEAR(replaced[2](0, 3), 10.0 - 5.0, 1e-12);
  EXPECT_NEAR(replaced[2](1, 3), 30.0, 1e-12);
  BvhReadOptions add;
  add.position = BvhPositionMode::Add;
  const auto added = world(read(kTwoJoints, add), 0);
  EXPECT_NEAR(added[0](0, 3), 11.0, 1e-12);
  EXPECT_NEAR(added[0](1, 3), 22.0, 1e-12);
  EXPECT_NEAR(added[0](2, 3), 33.0, 1e-12);
  // Frame 1 (all zero): replace puts the root at the origin, add at OFFSET.
  EXPECT_NEAR(world(read(kTwoJoints), 1)[0](1, 3), 0.0, 1e-12);
  EXPECT_NEAR(world(read(kTwoJoints, add), 1)[0](1, 3), 2.0, 1e-12);
}

TEST(BvhReader, RotationChannelsMultiplyInListedOrder) {
  // Zrotation Xrotation Yrotation: R = Rz·Rx·Ry.
  const std::string text =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n End Site\n {\n"
      "  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n30 40 50\n";
  const auto w = world(read(text), 0);
  const double z = 30 * kDeg, x = 40 * kDeg, y = 50 * kDeg;
  // (Rz·Rx·Ry)·(1,0,0), written out: Ry(1,0,0) = (cy, 0, −sy); Rx: (cy, sx·sy, −cx·sy); Rz.
  const double ax = std::cos(y), ay = std::sin(x) * std::sin(y), az = -std::cos(x) * std::sin(y);
  EXPECT_NEAR(w[1](0, 3), std::cos(z) * ax - std::sin(z) * ay, 1e-12);
  EXPECT_NEAR(w[1](1, 3), std::sin(z) * ax + std::cos(z) * ay, 1e-12);
  EXPECT_NEAR(w[1](2, 3), az, 1e-12);
}

TEST(BvhReader, OddButValidForms) {
  const std::string text =
      "\xEF\xBB\xBFHIERARCHY\r\n"
      "ROOT mixamorig:Hips\r\n"
      "{\r\n"
      "\tOFFSET\t0 .5 -0\r\n"
      "\tCHANNELS 3 Yrotation Xposition Zrotation\r\n"
      "\tJOINT Left Arm: ünïcødé\n"
      "\t{\n"
      "\t\tOFFSET 1e-05 0 0\n"
      "\t\tCHANNELS 0\n"
      "\t}\n"
      "\tJOINT Leg {\n"
      "\t\tOFFSET 0 -1 0\n"
      "\t\tCHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition\n"
      "\t}\n"
      "}\n"
      "ROOT Prop\n"
      "{\n"
      "  OFFSET 5 0 0\n"
      "  CHANNELS 1 Xposition\n"
      "}\n"
      "\n"
      "MOTION\r\n"
      "Frames:\t3\r\n"
      "Frame Time: .0083333\r\n"
      "\r\n"
      "1 2 3 0 0 0 1 2 3 +7\n"
      "\t-0 1E2 -3.5e-1   0 0 0 0 0 0 8  \r\n"
      "\n"
      "0 0 0 0 0 0 0 0 0 9";
  const BvhDocument doc = read(text);
  ASSERT_EQ(doc.skeleton.joint_count(), 4u);
  EXPECT_EQ(doc.skeleton.joints()[0].name, "mixamorig:Hips");
  EXPECT_EQ(doc.skeleton.joints()[1].name, "Left Arm: ünïcødé");
  EXPECT_EQ(doc.skeleton.joints()[2].name, "Leg");
  EXPECT_EQ(doc.skeleton.joints()[3].name, "Prop");
  EXPECT_EQ(doc.skeleton.joints()[3].parent, -1);
  EXPECT_EQ(doc.clip.frame_count(), 3u);
  EXPECT_NEAR(doc.clip.rate.fps(), 1 / 0.0083333, 1e-9);
  // Position channels come first in Φ, whatever the file's order: Hips.tx, Hips.ry, Hips.rz.
  EXPECT_EQ(doc.skeleton.dofs()[0].full_name, "mixamorig:Hips.tx");
  EXPECT_DOUBLE_EQ(doc.clip.frame(0)[0], 2.0);
  EXPECT_EQ(doc.clip.frame(0)[1], 1.0);
  EXPECT_DOUBLE_EQ(doc.clip.frame(1)[1], -0.0);
  EXPECT_DOUBLE_EQ(doc.clip.frame(1)[0], 100.0);
  EXPECT_EQ(doc.clip.frame(1)[2], -0.35);
  EXPECT_DOUBLE_EQ(doc.clip.frame(0)[9], 7.0);
  EXPECT_DOUBLE_EQ(doc.clip.frame(2)[9], 9.0);
}

TEST(BvhReader, EndSiteNamesAvoidTakenNames) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT A_end\n {\n  OFFSET 1 0 0\n"
      "  End Site\n  {\n   OFFSET 1 0 0\n  }\n }\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 1\n\n";
  const BvhDocument doc = read(text);
  ASSERT_EQ(doc.skeleton.joint_count(), 4u);
  EXPECT_EQ(doc.skeleton.joints()[1].name, "A_end");
  EXPECT_EQ(doc.skeleton.joints()[2].name, "A_end_end");
  EXPECT_EQ(doc.skeleton.joints()[3].name, "A_end2");
  BvhReadOptions drop;
  drop.end_sites = false;
  EXPECT_EQ(read(text, drop).skeleton.joint_count(), 2u);
}

TEST(BvhReader, DeepHierarchyNeedsNoRecursion) {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  const int depth = 10000;
  for (int i = 1; i < depth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  for (int i = 0; i < depth; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 1\n";
  for (int i = 0; i < depth; ++i) text += "0 ";
  text += "\n";
  const BvhDocument doc = read(text);
  EXPECT_EQ(doc.skeleton.joint_count(), static_cast<std::size_t>(depth));
  EXPECT_NEAR(world(doc, 0).back()(1, 3), depth, 1e-9);
}

TEST(BvhReader, TrustFrameDataTakesTheLines) {
  std::string text = kTwoJoints;
  text.replace(text.find("Frames: 2"), 9, "Frames: 5");
  const Diagnostic d = failure(text);
  EXPECT_EQ(d.line, 17u);
  EXPECT_NE(d.message.find("\"Frames: 5\" but the file has 2 motion lines"), std::string::npos) << d.message;
  BvhReadOptions trust;
  trust.trust_frame_data = true;
  std::vector<std::string> warnings;
  const Warnings sink{[](void* c, const std::string& m) { static_cast<std::vector<std::string>*>(c)->push_back(m); },
                      &warnings};
  EXPECT_EQ(read_bvh(text, "t.bvh", trust, sink).clip.frame_count(), 2u);
  EXPECT_EQ(warnings.size(), 1u);
}

TEST(BvhReader, HugeDeclaredFrameCountAllocatesNothingUpFront) {
  std::string text = kTwoJoints;
  text.replace(text.find("Frames: 2"), 9, "Frames: 999999999999");
  BvhReadOptions trust;
  trust.trust_frame_data = true;
  const BvhDocument doc = read(text, trust);
  EXPECT_EQ(doc.clip.frame_count(), 2u);
  EXPECT_LT(doc.clip.values.capacity(), 1000u);
}

struct ErrorCase {
  const char* name;
  std::string text;
  std::size_t line;
  std::size_t column;
  const char* message;
};

std::string with(std::string_view from, std::string_view to) {
  std::string text = kTwoJoints;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return text;
}

TEST(BvhReader, ErrorsNameLineAndColumn) {
  const ErrorCase cases[] = {
      {"missing closing brace", with("    }\n  }\n}\n", "    }\n  }\n"), 15, 1, "MOTION before the \"}\" that closes \"Hips\""},
      {"missing opening brace", with("  JOINT Spine\n  {\n", "  JOINT Spine\n"), 7, 5, "expected \"{\" after JOINT Spine"},
      {"stray closing brace", with("MOTION", "}\nMOTION"), 16, 1, "\"}\" without a matching \"{\""},
      {"unknown keyword", with("    OFFSET 0 10 0", "    OFSET 0 10 0"), 8, 5, "unknown keyword \"OFSET\" (did you mean \"OFFSET\"?)"},
      {"not HIERARCHY", with("HIERARCHY", "HIERARCHIE"), 1, 1, "expected \"HIERARCHY\""},
      {"fewer channel names", with("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 4 Zrotation Xrotation Yrotation"), 9, 14, "CHANNELS declares 4 channels but lists 3"},
      {"more channel names", with("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 2 Zrotation Xrotation Yrotation"), 9, 36, "CHANNELS declares 2 channels but lists more"},
      {"unknown channel", with("Xrotation Yrotation\n    End", "Xrotation Wrotation\n    End"), 9, 36, "unknown channel \"Wrotation\""},
      {"channel count 7", with("CHANNELS 3 Zrotation", "CHANNELS 7 Zrotation"), 9, 14, "expected a channel count from 0 to 6"},
      {"no OFFSET", with("    OFFSET 0 10 0\n", ""), 6, 3, "joint \"Spine\" has no OFFSET"},
      {"End Site without OFFSET", with("      OFFSET 0 5 0\n", ""), 10, 5, "End Site of \"Spine\" has no OFFSET"},
      {"OFFSET with two numbers", with("    OFFSET 0 10 0\n    CHANNELS", "    OFFSET 0 10\n    CHANNELS"), 9, 5, "expected an OFFSET coordinate, got \"CHANNELS\""},
      {"fewer numbers", with("0 0 0 0 0 0 0 0 0\n", "0 0 0 0 0 0 0 0\n"), 20, 16, "this motion line has 8 numbers; the 9 channels need 9"},
      {"more numbers", with("0 0 0 0 0 0 0 0 0\n", "0 0 0 0 0 0 0 0 0 0\n"), 20, 19, "more numbers on this motion line than the 9 channels need"},
      {"non-number", with("10 20 30", "10 2o 30"), 19, 4, "expected a number, got \"2o\""},
      {"NaN", with("10 20 30", "10 nan 30"), 19, 4, "\"nan\" is not a finite number"},
      {"Inf", with("10 20 30", "10 -inf 30"), 19, 4, "\"-inf\" is not a finite number"},
      {"huge", with("10 20 30", "10 1e999 30"), 19, 4, "\"1e999\" is not a finite number"},
      {"missing MOTION", std::string(kTwoJoints).substr(0, std::string(kTwoJoints).find("MOTION")), 16, 1, "missing MOTION section"},
      {"missing Frames", with("Frames: 2\n", ""), 17, 1, "expected \"Frames:\" after MOTION"},
      {"negative frames", with("Frames: 2", "Frames: -2"), 17, 9, "expected a whole number of frames"},
      {"too few lines", with("Frames: 2", "Frames: 3"), 17, 1, "\"Frames: 3\" but the file has 2 motion lines"},
      {"too many lines", with("Frames: 2", "Frames: 1"), 20, 1, "\"Frames: 1\" but the file has 2 motion lines"},
      {"zero frame time", with("Frame Time: 0.04", "Frame Time: 0"), 18, 13, "the frame time must be greater than 0"},
      {"negative frame time", with("Frame Time: 0.04", "Frame Time: -0.04"), 18, 13, "the frame time must be greater than 0"},
      {"duplicate joint", with("JOINT Spine", "JOINT Hips"), 6, 3, "duplicate joint name \"Hips\""},
      {"nameless joint", with("JOINT Spine", "JOINT"), 6, 8, "JOINT needs a name"},
      {"duplicate channel", with("Zrotation Xrotation Yrotation\n    End", "Zrotation Xrotation Zrotation\n    End"), 9, 36, "channel Zrotation is listed twice"},
      {"empty file", "", 1, 1, "expected \"HIERARCHY\""},
  };
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.name);
    const Diagnostic d = failure(c.text);
    EXPECT_EQ(d.file, "t.bvh");
    EXPECT_EQ(d.line, c.line);
    EXPECT_EQ(d.column, c.column);
    EXPECT_NE(d.message.find(c.message), std::string::npos) << d.message;
  }
}

}  // namespace
}  // namespace posec
