// Values that pass through posec unchanged in meaning come back as the same numbers: BVH → BVH,
// BVH → skeleton JSON + pose CSV or JSON → BVH, pose JSON → pose JSON and skeleton JSON → skeleton
// JSON, on every real BVH file and every sample. "The same number" is the same double (so "30.000"
// and "30", or "-0" and "0", are the same; "29.999999999999996" is not 30).
#include <cstdlib>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// A text's whitespace-separated tokens; those that read whole as a number are compared as doubles.
std::vector<std::string> tokens(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string token; in >> token;) out.push_back(token);
  return out;
}

bool same_token(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a);
  const double y = std::strtod(b.c_str(), &end_b);
  const bool numbers = end_a == a.c_str() + a.size() && end_b == b.c_str() + b.size() && !a.empty() && !b.empty();
  return numbers ? x == y : a == b;
}

// The same tokens, numbers as the same doubles; the first few that differ are listed. `skip_after`
// names a token whose successor is not compared (a Frames: count that --trust-frame-data mended).
void expect_same_numbers(const std::string& expected_text, const std::string& actual_text, const std::string& what,
                         const std::string& skip_after = "") {
  const std::vector<std::string> expected = tokens(expected_text);
  const std::vector<std::string> actual = tokens(actual_text);
  ASSERT_EQ(expected.size(), actual.size()) << what;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (same_token(expected[i], actual[i]) || (i > 0 && !skip_after.empty() && expected[i - 1] == skip_after)) continue;
    if (++differing <= 5) ADD_FAILURE() << what << ": token " << i << " is " << actual[i] << ", was " << expected[i];
  }
  EXPECT_EQ(differing, 0u) << what << ": " << differing << " of " << expected.size() << " tokens changed";
}

// A BVH as its hierarchy (tokens, CHANNELS lines left out), frame time and each frame's values by
// "joint channel": what it means, whatever order a joint's channels are listed in.
struct BvhMeaning {
  std::vector<std::string> hierarchy;
  std::string frame_time;
  std::vector<std::map<std::string, std::string>> frames;
};

BvhMeaning bvh_meaning(const std::string& text) {
  BvhMeaning m;
  const std::vector<std::string> t = tokens(text);
  std::vector<std::string> columns;
  std::string joint;
  std::size_t i = 0;
  for (; i < t.size() && t[i] != "MOTION"; ++i) {
    if (t[i] == "ROOT" || t[i] == "JOINT") joint = t[i + 1];
    if (t[i] == "CHANNELS") {
      const std::size_t n = std::stoul(t[i + 1]);
      for (std::size_t k = 0; k < n; ++k) columns.push_back(joint + " " + t[i + 2 + k]);
      i += 1 + n;
      continue;
    }
    m.hierarchy.push_back(t[i]);
  }
  // MOTION Frames: N Frame Time: T, then the rows.
  m.frame_time = t.at(i + 5);
  for (std::size_t k = i + 6; k + columns.size() <= t.size(); k += columns.size()) {
    auto& frame = m.frames.emplace_back();
    for (std::size_t c = 0; c < columns.size(); ++c) frame[columns[c]] = t[k + c];
    if (columns.empty()) break;
  }
  return m;
}

void expect_same_meaning(const std::string& expected_text, const std::string& actual_text, const std::string& what) {
  const BvhMeaning expected = bvh_meaning(expected_text);
  const BvhMeaning actual = bvh_meaning(actual_text);
  ASSERT_EQ(expected.hierarchy.size(), actual.hierarchy.size()) << what;
  for (std::size_t i = 0; i < expected.hierarchy.size(); ++i) {
    EXPECT_TRUE(same_token(expected.hierarchy[i], actual.hierarchy[i]))
        << what << ": " << actual.hierarchy[i] << ", was " << expected.hierarchy[i];
  }
  EXPECT_TRUE(same_token(expected.frame_time, actual.frame_time)) << what << ": Frame Time " << actual.frame_time;
  ASSERT_EQ(expected.frames.size(), actual.frames.size()) << what;
  std::size_t differing = 0;
  for (std::size_t f = 0; f < expected.frames.size(); ++f) {
    for (const auto& [column, value] : expected.frames[f]) {
      const auto it = actual.frames[f].find(column);
      if (it != actual.frames[f].end() && same_token(value, it->second)) continue;
      if (++differing <= 5) {
        ADD_FAILURE() << what << ": frame " << f << " " << column << " is "
                      << (it == actual.frames[f].end() ? std::string("missing") : it->second) << ", was " << value;
      }
    }
  }
  EXPECT_EQ(differing, 0u) << what;
}

// A pose file's frames by DoF name (dense or object rows), and its rate key and value.
struct PoseValues {
  std::map<std::string, std::vector<double>> by_dof;
  std::string rate_key;
  double rate = 0.0;
};

PoseValues pose_values(const std::string& text) {
  const nlohmann::json doc = nlohmann::json::parse(text);
  PoseValues values;
  for (const char* key : {"fps", "frame_time"}) {
    if (doc.contains(key)) {
      values.rate_key = key;
      values.rate = doc[key].get<double>();
    }
  }
  const auto& frames = doc["frames"];
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].is_array()) {
      for (std::size_t d = 0; d < frames[f].size(); ++d) {
        values.by_dof[doc["dofs"][d].get<std::string>()].push_back(frames[f][d].get<double>());
      }
    } else {
      for (const auto& [name, value] : frames[f].items()) values.by_dof[name].push_back(value.get<double>());
    }
  }
  return values;
}

class ExactValues : public Cli {
 protected:
  // The BVH's numbers come back from each way through posec that changes no value: as they were
  // through BVH alone, by joint and channel through posec's JSON (whose custom joints list
  // translations before rotations, as the product has them).
  void check_bvh(const fs::path& source) {
    SCOPED_TRACE(source.filename().string());
    const std::string input = source.string();
    const std::string original = slurp(source);
    std::vector<std::string> read = {"--trust-frame-data"};
    Result run = posec({"convert", input, "-o", "direct.bvh"});
    // A Frames: count that disagrees with the lines is mended only when asked, and then differs.
    const bool mended = run.status != 0 && run.err.find("--trust-frame-data") != std::string::npos;
    if (!mended) read.clear();
    auto convert = [&](std::vector<std::string> args) {
      args.insert(args.begin(), "convert");
      args.insert(args.end(), read.begin(), read.end());
      const Result r = posec(args);
      EXPECT_EQ(r.status, 0) << r.err;
      return r;
    };
    convert({input, "-o", "direct.bvh"});
    expect_same_numbers(original, slurp(dir_ / "direct.bvh"), "BVH → BVH", mended ? "Frames:" : "");
    const Result to_csv = convert({input, "-o", "c.skeleton.json", "--poses", "c.pose.csv"});
    convert({"c.skeleton.json", "c.pose.csv", "-o", "csv.bvh"});
    if (bvh_meaning(original).frames.size() == 1) {
      // A pose CSV of one frame cannot hold its rate: posec says so when it is not the default.
      EXPECT_NE(to_csv.err.find("a pose CSV of one frame holds no frame rate"), std::string::npos) << to_csv.err;
      expect_same_meaning(original,
                          std::regex_replace(slurp(dir_ / "csv.bvh"), std::regex("Frame Time: [^\n]*"),
                                             "Frame Time: " + bvh_meaning(original).frame_time),
                          "BVH → JSON + pose CSV → BVH");
    } else {
      expect_same_meaning(original, slurp(dir_ / "csv.bvh"), "BVH → JSON + pose CSV → BVH");
    }
    convert({input, "-o", "j.skeleton.json", "--poses", "j.pose.json"});
    convert({"j.skeleton.json", "j.pose.json", "-o", "json.bvh"});
    expect_same_meaning(original, slurp(dir_ / "json.bvh"), "BVH → JSON + pose JSON → BVH");
    convert({"j.skeleton.json", "j.pose.json", "-o", "k.skeleton.json", "--poses", "k.pose.json"});
    expect_same_numbers(slurp(dir_ / "j.pose.json"), slurp(dir_ / "k.pose.json"), "pose JSON → pose JSON");
    expect_same_numbers(slurp(dir_ / "j.skeleton.json"), slurp(dir_ / "k.skeleton.json"), "skeleton JSON → skeleton JSON");
  }
};

// One test a real file, so that ctest runs them side by side.
class ExactValuesReal : public ExactValues, public ::testing::WithParamInterface<std::string> {};

TEST_P(ExactValuesReal, ComeBackWithTheirNumbers) {
  if (GetParam().empty()) GTEST_SKIP() << "no real BVH files (../shared/data/bvh or POSEC_TEST_DATA)";
  check_bvh(real_bvh_dir() / GetParam());
}

INSTANTIATE_TEST_SUITE_P(RealBvhFiles, ExactValuesReal, ::testing::ValuesIn(real_bvh_names_or_none()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return test_name_of(info.param); });

TEST_F(ExactValues, SampleBvhComesBackWithItsNumbers) { check_bvh(kSource / "samples/bvh/odd_forms.bvh"); }

// The samples' skeletons and pose files, through posec's JSON and CSV writers and back; `info`
// prints their limits and rest values as the file gives them.
TEST_F(ExactValues, SamplesComeBackWithTheirNumbers) {
  const std::pair<const char*, const char*> samples[] = {
      {"arm/arm.skeleton.json", "arm/wave.pose.json"},
      {"humanoid/humanoid.skeleton.json", "humanoid/walk.pose.json"},
      {"showcase/showcase.skeleton.json", "showcase/sweep.pose.json"}};
  for (const auto& [skeleton, pose] : samples) {
    SCOPED_TRACE(skeleton);
    ASSERT_EQ(posec({"convert", sample(skeleton), sample(pose), "-o", "a.skeleton.json", "--poses", "a.pose.json"}).status, 0);
    ASSERT_EQ(posec({"convert", "a.skeleton.json", "a.pose.json", "-o", "b.skeleton.json", "--poses", "b.pose.csv"}).status, 0);
    ASSERT_EQ(posec({"convert", "b.skeleton.json", "b.pose.csv", "-o", "c.skeleton.json", "--poses", "c.pose.json"}).status, 0);
    expect_same_numbers(slurp(dir_ / "a.skeleton.json"), slurp(dir_ / "c.skeleton.json"), "skeleton JSON through JSON and CSV");
    expect_same_numbers(slurp(dir_ / "a.pose.json"), slurp(dir_ / "c.pose.json"), "pose JSON through pose CSV");
    // Every value the sample gives is the value written, and so is its frame rate.
    const PoseValues given = pose_values(slurp(kSource / "samples" / pose));
    const PoseValues written = pose_values(slurp(dir_ / "a.pose.json"));
    EXPECT_EQ(written.rate_key, given.rate_key.empty() ? "fps" : given.rate_key);
    if (!given.rate_key.empty()) {
      EXPECT_EQ(written.rate, given.rate);
    }
    for (const auto& [name, values] : given.by_dof) {
      if (values.size() != written.by_dof.at(name).size()) continue;  // object rows that leave it out
      EXPECT_EQ(values, written.by_dof.at(name)) << name;
    }
    // The skeleton's own numbers (offsets, rest values, limits) survive its writer.
    const nlohmann::json original = nlohmann::json::parse(slurp(kSource / "samples" / skeleton));
    const nlohmann::json rewritten = nlohmann::json::parse(slurp(dir_ / "a.skeleton.json"));
    for (std::size_t j = 0; j < original["joints"].size(); ++j) {
      for (const char* key : {"offset", "limits", "rest"}) {
        if (original["joints"][j].contains(key)) {
          EXPECT_EQ(original["joints"][j][key], rewritten["joints"][j][key]) << j << " " << key;
        }
      }
    }
  }
  const Result info = posec({"info", sample("arm/arm.skeleton.json")});
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("[-120, 120]"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("elbow.angle  angle  10 deg  [0, 150]"), std::string::npos) << info.out;
}

// A BVH's Frame Time survives a pose CSV's time column and a pose JSON, digit for digit.
TEST_F(ExactValues, FrameTimeSurvivesPoseFiles) {
  write_file(dir_ / "clip.bvh",
             "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n\tEnd Site\n"
             "\t{\n\t\tOFFSET 0 5 0\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.0333333\n30 126.771 -0\n0 0 0\n1 2 3\n");
  for (const char* poses : {"p.pose.csv", "p.pose.json"}) {
    SCOPED_TRACE(poses);
    ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "p.skeleton.json", "--poses", poses}).status, 0);
    ASSERT_EQ(posec({"convert", "p.skeleton.json", poses, "-o", "back.bvh"}).status, 0);
    const std::string back = slurp(dir_ / "back.bvh");
    EXPECT_NE(back.find("Frame Time: 0.0333333\n30 126.771 0\n"), std::string::npos) << back;
  }
}

}  // namespace
