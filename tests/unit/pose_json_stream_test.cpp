// Pose JSON parsed as it is read must give what reading the whole text gives, wherever the text's
// pieces break: the same values to the bit, the same errors at the same places. Values and syntax
// verdicts are also checked against nlohmann's DOM parse, which shares no code with the reader.
#include <gtest/gtest.h>


#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "posec/formats/input.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

// A JSON number text of many forms: integers, -0, exponents, long digit strings, denormals.
std::string number_text(std::mt19937_64& rng) {
  char text[64];
  switch (rng() % 40) {  // the long digit strings (4, 6) are rare: they take the slow, exact path
    case 0: return std::to_string(static_cast<long long>(rng() % 2001) - 1000);
    case 1: return "-0";
    case 2: std::snprintf(text, sizeof text, "%.17g", std::uniform_real_distribution<double>(-200, 200)(rng)); break;
    case 3: std::snprintf(text, sizeof text, "%.4E", std::uniform_real_distribution<double>(-1, 1)(rng)); break;
    case 4: return "0.1000000000000000055511151231257827021181583404541015625";
    case 5: return rng() % 2 ? "5e-324" : "-2.2250738585072014e-309";
    case 6: return "123456789012345678901";
    default: std::snprintf(text, sizeof text, "%.6f", std::uniform_real_distribution<double>(-180, 180)(rng)); break;
  }
  return text;
}

// A quoted DoF name, now and then spelt with escapes.
std::string quoted(const std::string& name, std::mt19937_64& rng) {
  if (rng() % 4 != 0) return "\"" + name + "\"";
  char first[8];
  std::snprintf(first, sizeof first, "\\u%04x", static_cast<unsigned char>(name[0]));
  return "\"" + std::string(first) + name.substr(1) + "\"";
}

// The humanoid's poses, in radians (the skeleton's degrees times 180/π as read), `frames` rows of random
// numbers, dense or as objects, with LF or CRLF line ends and uneven blanks. `order` lists the
// top-level keys in the order they are written.
std::string long_pose_json(const Skeleton& skeleton, std::size_t frames, bool dense,
                           const std::vector<std::string>& order, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::string> names;
  for (const Dof& dof : skeleton.dofs()) names.push_back(dof.full_name);
  auto blank = [&]() -> std::string {
    switch (rng() % 5) {
      case 0: return "";
      case 1: return "\n  ";
      case 2: return "\r\n\t";
      default: return " ";
    }
  };
  std::string rows = "[" + blank();
  for (std::size_t f = 0; f < frames; ++f) {
    if (f > 0) rows += "," + blank();
    rows += dense ? "[" : "{";
    std::size_t written = 0;
    for (std::size_t d = 0; d < names.size(); ++d) {
      if (!dense && rng() % 5 == 0) continue;  // at rest
      if (written++ > 0) rows += "," + blank();
      if (!dense) rows += quoted(names[d], rng) + ":" + blank();
      rows += number_text(rng);
    }
    rows += dense ? "]" : "}";
  }
  rows += blank() + "]";
  std::string dofs = "[";
  for (std::size_t d = 0; d < names.size(); ++d) dofs += (d ? ", " : "") + quoted(names[d], rng);
  dofs += "]";
  std::string text = "{";
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::string& key = order[k];
    if (key == "dofs" && !dense) continue;
    text += (text.size() > 1 ? ",\n " : "") + ("\"" + key + "\": ");
    if (key == "format") text += "\"posec-pose\"";
    if (key == "version") text += "1";
    if (key == "fps") text += "60";
    if (key == "units") text += "{\"angle\": \"rad\"}";
    if (key == "dofs") text += dofs;
    if (key == "frames") text += rows;
  }
  return text + "}\n";
}

const std::vector<std::string> kPosecOrder = {"format", "version", "fps", "units", "dofs", "frames"};

class PoseJsonStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    skeleton_ = read_skeleton_json(test::read_text(test::source_dir() / "samples/humanoid/humanoid.skeleton.json"),
                                   "humanoid");
  }
  std::string write(const std::string& name, const std::string& text) const { return scratch_.write(name, text); }
  // Reads the file through open_pose_stream with `head_bytes` read first, so that the pieces
  // break the text at head, then at head + 1 MiB and onwards.
  Clip read_streamed(const std::string& path, std::size_t head_bytes, std::uint64_t* first_piece_at = nullptr) const {
    InputStream input(path);
    std::string head;
    (void)input.read_more(head, head_bytes);
    const auto stream = open_pose_stream(input, std::move(head), skeleton_, {}, {});
    Clip clip;
    clip.dof_count = skeleton_.dof_count();
    FrameValues piece;
    while (const std::size_t count = stream->next(piece)) {
      if (first_piece_at != nullptr && clip.frames == 0) *first_piece_at = stream->bytes_read();
      clip.append_piece(piece, count);
    }
    clip.rate = stream->rate();
    return clip;
  }

  test::ScratchDir scratch_{"posec_pose_json_stream"};
  Skeleton skeleton_;
};

void expect_same_bits(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  EXPECT_TRUE(a.rate == b.rate);
  ASSERT_EQ(a.values.size(), b.values.size());
  if (std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0) return;
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a.values[i]), std::bit_cast<std::uint64_t>(b.values[i])) << "value " << i;
  }
}

std::string error_text(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

constexpr std::size_t kHeads[] = {1, 17, 65536, 1000003};

TEST_F(PoseJsonStreamTest, PiecesGiveTheWholeTextsBits) {
  for (const bool dense : {true, false}) {
    SCOPED_TRACE(dense ? "dense rows" : "object rows");
    const std::string text = long_pose_json(skeleton_, 16000, dense, kPosecOrder, dense ? 1 : 2);
    ASSERT_GT(text.size(), 2u << 20);
    const std::string path = write("long.pose.json", text);
    const Clip whole = read_pose_json(text, path, skeleton_, {}, {});
    ASSERT_EQ(whole.frame_count(), 16000u);
    EXPECT_EQ(whole.rate.fps(), 60.0);

    // Independently of the reader: nlohmann's DOM holds the same numbers (the file's radians in
    // degrees for angles, lengths as they are; the humanoid has no quaternions), and the rest
    // values, exactly, where an object row has none.
    const nlohmann::json document = nlohmann::json::parse(text);
    const std::vector<double> rest = skeleton_.rest_pose();
    for (std::size_t f = 0; f < whole.frame_count(); f += 7) {
      const nlohmann::json& row = document["frames"][f];
      for (std::size_t d = 0; d < skeleton_.dof_count(); ++d) {
        const double to_degrees = skeleton_.dofs()[d].kind == DofKind::Angle ? 180.0 / std::numbers::pi : 1.0;
        double expected = rest[d];
        if (dense) {
          expected = row[d].get<double>() * to_degrees;
        } else if (const auto it = row.find(skeleton_.dofs()[d].full_name); it != row.end()) {
          expected = it->get<double>() * to_degrees;
        }
        ASSERT_EQ(std::bit_cast<std::uint64_t>(whole.frame(f)[d]), std::bit_cast<std::uint64_t>(expected))
            << "frame " << f << " DoF " << d;
      }
    }

    for (const std::size_t head : kHeads) {
      SCOPED_TRACE("head " + std::to_string(head));
      std::uint64_t first_piece_at = 0;
      expect_same_bits(read_streamed(path, head, &first_piece_at), whole);
      // With "frames" last, frames come out long before the text has all been read.
      EXPECT_LT(first_piece_at, text.size() / 2);
    }
  }
}

TEST_F(PoseJsonStreamTest, KeysInAnotherOrderReadTheSame) {
  for (const bool dense : {true, false}) {
    SCOPED_TRACE(dense ? "dense rows" : "object rows");
    const std::string posec_order = long_pose_json(skeleton_, 3000, dense, kPosecOrder, 3);
    const std::string frames_first =
        long_pose_json(skeleton_, 3000, dense, {"frames", "dofs", "units", "fps", "version", "format"}, 3);
    ASSERT_NE(posec_order, frames_first);
    const Clip expected = read_pose_json(posec_order, "a.pose.json", skeleton_, {}, {});
    EXPECT_EQ(expected.rate.fps(), 60.0);
    expect_same_bits(read_pose_json(frames_first, "a.pose.json", skeleton_, {}, {}), expected);
    const std::string path = write("first.pose.json", frames_first);
    for (const std::size_t head : kHeads) expect_same_bits(read_streamed(path, head), expected);
  }
}

// Without "units", a later key could still change how the rows read; the file's end tells whether
// one does. When "frames" closes the document the rows stream, else they are held to the end.
TEST_F(PoseJsonStreamTest, WithoutUnitsRowsStreamWhenFramesEndsTheFile) {
  for (const bool dense : {true, false}) {
    SCOPED_TRACE(dense ? "dense rows" : "object rows");
    const std::string text = long_pose_json(skeleton_, 16000, dense, {"format", "version", "fps", "dofs", "frames"}, 4);
    const std::string path = write("no_units.pose.json", text);
    const Clip whole = read_pose_json(text, path, skeleton_, {}, {});
    for (const std::size_t head : {std::size_t{1}, std::size_t{65536}}) {
      std::uint64_t first_piece_at = 0;
      expect_same_bits(read_streamed(path, head, &first_piece_at), whole);
      EXPECT_LT(first_piece_at, text.size() / 2);
    }
    // "units" after the rows: held, and read in radians as it says.
    const std::string units_last =
        long_pose_json(skeleton_, 3000, dense, {"format", "version", "fps", "dofs", "frames", "units"}, 5);
    const std::string units_first = long_pose_json(skeleton_, 3000, dense, kPosecOrder, 5);
    const std::string late = write("units_last.pose.json", units_last);
    std::uint64_t first_piece_at = 0;
    expect_same_bits(read_streamed(late, 65536, &first_piece_at),
                     read_pose_json(units_first, "a.pose.json", skeleton_, {}, {}));
    EXPECT_GE(first_piece_at, units_last.size() - 64);
  }
}

TEST_F(PoseJsonStreamTest, SameErrorsWherePiecesBreak) {
  const std::string good = long_pose_json(skeleton_, 7000, true, kPosecOrder, 4);
  ASSERT_GT(good.size(), 1u << 20);
  const std::size_t late = good.find("],", good.size() - 5000);
  ASSERT_NE(late, std::string::npos);
  struct Case {
    const char* name;
    std::string text;
    std::size_t at;      // where the fault is
    bool syntax;         // nlohmann's DOM parse rejects it too
  };
  std::vector<Case> cases;
  auto with = [&](const char* name, std::string insert, bool syntax) {
    cases.push_back({name, good.substr(0, late) + insert + good.substr(late), late, syntax});
  };
  with("an invalid literal after a row's numbers", ", tru\"e", true);
  with("a string in a number's place", ", \"7\"", false);
  with("a number out of range", ", 1e400", true);
  with("a bad escape", ", \"\\x\"", true);
  with("a row of the wrong length", ", 1", false);
  cases.push_back({"a truncated text", good.substr(0, late + 1), late, true});
  cases.push_back({"a duplicate key at the end", good.substr(0, good.size() - 2) + ", \"fps\": 1}\n", good.size(),
                   false});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write("bad.pose.json", c.text);
    const std::string whole = error_text([&] { (void)read_pose_json(c.text, path, skeleton_, {}, {}); });
    ASSERT_NE(whole, "no error");
    bool dom_rejects = false;
    try {
      const nlohmann::json parsed = nlohmann::json::parse(c.text);
    } catch (const nlohmann::json::exception&) {
      dom_rejects = true;
    }
    EXPECT_EQ(dom_rejects, c.syntax) << whole;
    std::vector<std::size_t> heads(std::begin(kHeads), std::end(kHeads));
    for (std::size_t k = 0; k < 8; ++k) heads.push_back(c.at - 2 + k);  // a break in the faulty token
    for (const std::size_t head : heads) {
      SCOPED_TRACE("head " + std::to_string(head));
      EXPECT_EQ(error_text([&] { (void)read_streamed(path, head); }), whole);
    }
  }
}

TEST_F(PoseJsonStreamTest, SyntaxErrorsAreWhereAndAsNlohmannSaysEvenAfterLongText) {
  // A string's quote, the line and the column are counted across the pieces already dropped.
  const std::string good = long_pose_json(skeleton_, 8000, true, kPosecOrder, 5);
  const std::string text = good.substr(0, good.size() - 3) + "\n  ,nul]}";
  const std::string path = write("bad.pose.json", text);
  const std::size_t last = text.size() - 2;  // the "]" where "null" was due: nlohmann's error names it
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < last; ++i) {
    if (text[i] == '\n') ++line, line_start = i + 1;
  }
  std::string dom_message;
  try {
    const nlohmann::json parsed = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    dom_message = e.what();
  }
  const std::string message = error_text([&] { (void)read_streamed(path, 65536); });
  EXPECT_EQ(message.rfind(path + ":" + std::to_string(line) + ":" + std::to_string(last - line_start + 1) +
                              ": syntax error",
                          0),
            0u)
      << message;
  EXPECT_NE(dom_message.find(message.substr(message.find("syntax error"))), std::string::npos) << dom_message;
}

TEST_F(PoseJsonStreamTest, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const std::string texts[] = {
      "{\"format\": \"posec-pose\", \"version\": " + deep + ", \"frames\": [{}]}",
      "{\"format\": \"posec-pose\", \"version\": 1, \"frames\": [" + deep + "]}",
      "{\"format\": \"posec-pose\", \"version\": 1, \"frames\": [" + std::string(200000, '['),
  };
  for (const std::string& text : texts) {
    const std::string path = write("deep.pose.json", text);
    const std::string whole = error_text([&] { (void)read_pose_json(text, path, skeleton_, {}, {}); });
    EXPECT_NE(whole, "no error");
    EXPECT_EQ(error_text([&] { (void)read_streamed(path, 17); }), whole);
    EXPECT_NE(error_text([&] { check_pose_structure(PoseFormat::Json, text, path); }), "no error");
  }
}

}  // namespace
}  // namespace posec
