// Number text, CSV quoting and the all-or-nothing output file.
#include <gtest/gtest.h>

#include <charconv>
#include <clocale>
#include <filesystem>
#include <fstream>

#include "posec/base/error.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "posec/formats/world_csv.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

TEST(NumberFormat, ShortestRoundTripAndPrecision) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(1.0), "1");
  EXPECT_EQ(format_number(1e-300), "1e-300");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(2.0 / 3.0, 4), "0.6667");
  EXPECT_EQ(format_number(-1e-20, 3), "-1e-20");
  for (double x : {0.1, 1.0 / 3.0, 6.02214076e23, -4.9e-324, 123456789.125}) {
    const std::string text = format_number(x);
    double back = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), back);
    EXPECT_EQ(back, x) << text;
  }
}

TEST(NumberFormat, IgnoresTheLocale) {
  // A comma-decimal locale must not change a single byte (skipped where none is installed).
  if (std::setlocale(LC_ALL, "de_DE.UTF-8") == nullptr && std::setlocale(LC_ALL, "fr_FR.UTF-8") == nullptr) {
    GTEST_SKIP() << "no comma-decimal locale installed";
  }
  EXPECT_EQ(format_number(0.5), "0.5");
  std::setlocale(LC_ALL, "C");
}

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("posec-output-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(OutputFileTest, AppearsOnlyOnCommit) {
  const std::string path = (dir_ / "out.csv").string();
  {
    OutputFile out(path);
    out.write("hello");
    EXPECT_FALSE(fs::exists(path));
    out.commit();
  }
  EXPECT_EQ(test::read_text(path), "hello");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, AbandonedLeavesTheOldFileAndNoTemporary) {
  const std::string path = (dir_ / "out.csv").string();
  std::ofstream(path) << "old";
  {
    OutputFile out(path);
    out.write("new");
  }
  EXPECT_EQ(test::read_text(path), "old");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(OutputFileTest, MissingFolderIsAnError) {
  EXPECT_THROW({ OutputFile out((dir_ / "no/such/dir/out.csv").string()); }, InputError);
}

TEST_F(OutputFileTest, SameFile) {
  const std::string path = (dir_ / "a").string();
  std::ofstream(path) << "x";
  EXPECT_TRUE(same_file(path, (dir_ / "." / "a").string()));
  EXPECT_FALSE(same_file(path, (dir_ / "b").string()));
  EXPECT_FALSE(same_file("-", "-"));
}

TEST_F(OutputFileTest, CsvQuotesNamesAsRfc4180Says) {
  const Skeleton skeleton = read_skeleton_json(
      R"({"format": "posec-skeleton", "version": 1, "joints": [
        {"name": "a,b", "type": "fixed"}, {"name": "say \"hi\"", "type": "fixed"},
        {"name": "mixamorig:Hips", "type": "fixed", "offset": [1, 2, 3]}]})",
      "q.json");
  const std::string path = (dir_ / "q.csv").string();
  {
    OutputFile out(path);
    WorldCsvOptions positions;
    positions.layout = CsvLayout::Positions;
    WorldCsvWriter writer(out, skeleton, FrameRate::per_second(30.0), positions);
    Affine world[3];
    world[2].m[3] = 1;
    world[2].m[7] = 2;
    world[2].m[11] = 3;
    writer.write_frames(0, 1, world);
    writer.finish();
    out.commit();
  }
  EXPECT_EQ(test::read_text(path),
            "frame,time,joint,x,y,z\n"
            "0,0,\"a,b\",0,0,0\n"
            "0,0,\"say \"\"hi\"\"\",0,0,0\n"
            "0,0,mixamorig:Hips,1,2,3\n");
}

}  // namespace
}  // namespace posec
