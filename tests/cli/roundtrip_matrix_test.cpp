// Every pair of formats posec writes and reads: a clip in one format (BVH, GLB, glTF, skeleton JSON
// + pose CSV, skeleton JSON + pose JSON) written with defaults into each other (and into world CSV,
// which diff reads), and `posec diff` of the source against what was written says the same, on
// every real BVH file and every sample. Sources other than BVH are made from the BVH (or the
// sample) by posec first, then used as given.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// A clip in one format: the files `convert` takes, and the options `diff` needs for them.
struct Form {
  std::string name;
  std::vector<std::string> convert_inputs;  // what `convert` reads
  std::vector<std::string> diff_side;       // a diff side: the file, and --pose-X FILE for JSON
};

struct Target {
  const char* name;
  std::vector<std::string> outputs;  // -o FILE [--poses FILE]
};

const Target kTargets[] = {
    {"bvh", {"-o", "t.bvh"}},
    {"glb", {"-o", "t.glb"}},
    {"gltf", {"-o", "t.gltf"}},
    {"json+csv", {"-o", "t.skeleton.json", "--poses", "t.pose.csv"}},
    {"json+json", {"-o", "t.skeleton.json", "--poses", "t.pose.json"}},
    {"world csv", {"-o", "t.csv"}},
};

class RoundTrip : public Cli {
 protected:
  // Converts `source` into every target and diffs each against it. `bvh_ok`: BVH can hold the
  // skeleton (scale and shear joints it cannot, and posec refuses those).
  void check_targets(const Form& source, const std::vector<std::string>& read, bool bvh_ok) {
    for (const Target& target : kTargets) {
      SCOPED_TRACE(source.name + " → " + target.name);
      for (const char* stale : {"t.bvh", "t.glb", "t.gltf", "t.bin", "t.skeleton.json", "t.pose.csv", "t.pose.json", "t.csv"}) {
        fs::remove(dir_ / stale);
      }
      std::vector<std::string> args = {"convert"};
      args.insert(args.end(), source.convert_inputs.begin(), source.convert_inputs.end());
      args.insert(args.end(), target.outputs.begin(), target.outputs.end());
      args.insert(args.end(), read.begin(), read.end());
      const Result written = posec(args);
      if (!bvh_ok && std::string(target.name) == "bvh") {
        EXPECT_EQ(written.status, 2);
        EXPECT_NE(written.err.find("which BVH cannot represent"), std::string::npos) << written.err;
        continue;
      }
      ASSERT_EQ(written.status, 0) << written.err;
      std::vector<std::string> diff = {"diff"};
      diff.insert(diff.end(), source.diff_side.begin(), source.diff_side.end());
      diff.push_back(target.outputs[1]);
      if (target.outputs.size() > 2) diff.insert(diff.end(), {"--pose-b", target.outputs[3]});
      diff.insert(diff.end(), read.begin(), read.end());
      const Result compared = posec(diff);
      EXPECT_EQ(compared.status, 0) << compared.out << compared.err;
    }
  }

  // The clip in every source form, made from `base` (a BVH, or a skeleton JSON and pose file).
  void check_all(const Form& base, const std::vector<std::string>& read, bool bvh_ok) {
    check_targets(base, read, bvh_ok);
    const std::pair<const char*, std::vector<std::string>> made[] = {
        {"glb", {"-o", "s.glb"}},
        {"gltf", {"-o", "s.gltf"}},
        {"json+csv", {"-o", "s.skeleton.json", "--poses", "s.pose.csv"}},
        {"json+json", {"-o", "s.skeleton.json", "--poses", "s.pose.json"}},
    };
    for (const auto& [name, outputs] : made) {
      std::vector<std::string> args = {"convert"};
      args.insert(args.end(), base.convert_inputs.begin(), base.convert_inputs.end());
      args.insert(args.end(), outputs.begin(), outputs.end());
      args.insert(args.end(), read.begin(), read.end());
      const Result run = posec(args);
      ASSERT_EQ(run.status, 0) << run.err;
      Form form{name, {outputs[1]}, {outputs[1]}};
      if (outputs.size() > 2) {
        form.convert_inputs.push_back(outputs[3]);
        form.diff_side.insert(form.diff_side.end(), {"--pose-a", outputs[3]});
      }
      // A clip read back from glTF is the source now; BVH holds whatever glTF holds of a BVH.
      check_targets(form, read, bvh_ok);
    }
  }
};

// One test a real file, so that ctest runs them side by side.
class RoundTripReal : public RoundTrip, public ::testing::WithParamInterface<std::string> {};

TEST_P(RoundTripReal, ThroughEveryFormat) {
  if (GetParam().empty()) GTEST_SKIP() << "no real BVH files (../shared/data/bvh or POSEC_TEST_DATA)";
  const fs::path file = real_bvh_dir() / GetParam();
  // A Frames: count that disagrees with the lines is read as the lines say, on both sides.
  const Result check = posec({"validate", file.string()});
  const std::vector<std::string> read =
      check.err.find("--trust-frame-data") != std::string::npos ? std::vector<std::string>{"--trust-frame-data"}
                                                                 : std::vector<std::string>{};
  check_all({"bvh", {file.string()}, {file.string()}}, read, true);
}

INSTANTIATE_TEST_SUITE_P(RealBvhFiles, RoundTripReal, ::testing::ValuesIn(real_bvh_names_or_none()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return test_name_of(info.param); });

TEST_F(RoundTrip, SamplesThroughEveryFormat) {
  check_all({"bvh", {sample("bvh/odd_forms.bvh")}, {sample("bvh/odd_forms.bvh")}}, {}, true);
  const std::pair<const char*, const char*> samples[] = {
      {"arm/arm.skeleton.json", "arm/wave.pose.csv"},
      {"humanoid/humanoid.skeleton.json", "humanoid/walk.pose.json"},
      {"showcase/showcase.skeleton.json", "showcase/sweep.pose.json"}};
  for (const auto& [skeleton, pose] : samples) {
    SCOPED_TRACE(skeleton);
    const bool bvh_ok = std::string(skeleton).find("showcase") == std::string::npos;
    check_all({"json", {sample(skeleton), sample(pose)}, {sample(skeleton), "--pose-a", sample(pose)}}, {}, bvh_ok);
  }
}

}  // namespace
