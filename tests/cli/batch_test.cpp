// Batches report every failure, whatever the order of the inputs and the number of workers.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

const char* kClip =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 3 Xposition Yposition Zposition\n"
    "\tEnd Site\n\t{\n\t\tOFFSET 0 5 0\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n0 90 0\n1 91 2\n";

// An empty file and a word of garbage beside a good clip: with and without --fail-fast, in every
// order and at -j 1 to 4, each failure is printed and counted, and the run exits 2.
TEST_F(Cli, BatchReportsEveryFailureWhateverTheOrderAndWorkers) {
  write_file(dir_ / "good.bvh", kClip);
  write_file(dir_ / "empty.bvh", "");
  write_file(dir_ / "garbage.bvh", "garbage");
  const std::vector<std::vector<std::string>> orders = {
      {"good.bvh", "empty.bvh", "garbage.bvh"}, {"empty.bvh", "good.bvh", "garbage.bvh"},
      {"garbage.bvh", "empty.bvh", "good.bvh"}, {"empty.bvh", "garbage.bvh", "good.bvh"}};
  for (const auto& order : orders) {
    for (const char* jobs : {"1", "2", "3", "4"}) {
      for (const bool fail_fast : {false, true}) {
        SCOPED_TRACE(order[0] + " " + order[1] + " " + order[2] + " -j " + jobs + (fail_fast ? " --fail-fast" : ""));
        fs::remove_all(dir_ / "out");
        std::vector<std::string> args = {"convert"};
        args.insert(args.end(), order.begin(), order.end());
        args.insert(args.end(), {"--out-dir", "out", "--to", "csv", "-j", jobs});
        if (fail_fast) args.push_back("--fail-fast");
        const Result run = posec(args);
        EXPECT_EQ(run.status, 2) << run.err;
        const bool good_ran = fs::exists(dir_ / "out/good.csv");
        std::size_t failures_printed = 0;
        for (const char* bad : {"empty.bvh", "garbage.bvh"}) {
          failures_printed += run.err.find(std::string("posec: error: ") + bad) != std::string::npos ? 1 : 0;
        }
        // Without --fail-fast everything runs; with it, at least the first failure is reported,
        // and whatever ran is counted as what it did.
        if (!fail_fast) {
          EXPECT_TRUE(good_ran);
          EXPECT_EQ(failures_printed, 2u) << run.err;
          EXPECT_NE(run.err.find("posec: 1 of 3 written to out, 2 failed\n"), std::string::npos) << run.err;
          continue;
        }
        EXPECT_GE(failures_printed, 1u) << run.err;
        const std::size_t not_started = 3 - failures_printed - (good_ran ? 1 : 0);
        std::string summary = "posec: " + std::to_string(good_ran ? 1 : 0) + " of 3 written to out, " +
                              std::to_string(failures_printed) + " failed";
        if (not_started > 0) summary += ", " + std::to_string(not_started) + " not started (--fail-fast)";
        EXPECT_NE(run.err.find(summary + "\n"), std::string::npos) << run.err;
      }
    }
  }
}

}  // namespace
