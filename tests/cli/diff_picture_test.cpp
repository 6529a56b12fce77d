// `posec diff --picture`: written only when the sides differ (always with --picture-always), the
// joint that differs circled in the worst frame, the same bytes twice, nothing on error.
#include <cairo.h>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// The walk's world CSV, and a copy whose lowerleg_l is moved in frame 7 (its m03 set to 0.5).
class DiffPicture : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    ASSERT_EQ(posec({"compile", sample("humanoid/humanoid.skeleton.json"), sample("humanoid/walk.pose.csv"), "-o", "a.csv"}).status, 0);
    std::string moved;
    for (const auto& row : parse_csv(slurp(dir_ / "a.csv"))) {
      std::vector<std::string> cells = row;
      if (cells[0] == "7" && cells[2] == "lowerleg_l") cells[6] = "0.5";
      for (std::size_t i = 0; i < cells.size(); ++i) moved += (i ? "," : "") + cells[i];
      moved += "\n";
    }
    write_file(dir_ / "b.csv", moved);
  }
};

// Pixels of the circles' red, outside the legend in the top right corner.
std::size_t red_pixels(const fs::path& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  std::size_t n = 0;
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  for (int y = 0; y < h; ++y) {
    const unsigned char* row = cairo_image_surface_get_data(s) + y * cairo_image_surface_get_stride(s);
    for (int x = 0; x < w; ++x) {
      if (x > w - 130 && y < 80) continue;
      const unsigned char* p = row + 4 * x;
      n += std::abs(p[2] - 214) < 30 && std::abs(p[1] - 38) < 30 && std::abs(p[0] - 41) < 30 ? 1 : 0;
    }
  }
  cairo_surface_destroy(s);
  return n;
}

TEST_F(DiffPicture, WrittenWhenTheSidesDifferWithTheJointCircled) {
  const Result r = posec({"diff", "a.csv", "b.csv", "--picture", "d.png"});
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_TRUE(fs::exists(dir_ / "d.png"));
  EXPECT_GT(red_pixels(dir_ / "d.png"), 100u);
  ASSERT_EQ(posec({"diff", "a.csv", "b.csv", "--picture", "e.png"}).status, 1);
  EXPECT_EQ(slurp(dir_ / "d.png"), slurp(dir_ / "e.png"));
  for (const char* ext : {"svg", "pdf"}) {
    EXPECT_EQ(posec({"diff", "a.csv", "b.csv", "--picture", std::string("d.") + ext, "--picture-size", "400x500"}).status, 1);
    EXPECT_TRUE(fs::exists(dir_ / (std::string("d.") + ext))) << ext;
  }
}

TEST_F(DiffPicture, NotWrittenWhenTheSame) {
  EXPECT_EQ(posec({"diff", "a.csv", "a.csv", "--picture", "same.png"}).status, 0);
  EXPECT_FALSE(fs::exists(dir_ / "same.png"));
  EXPECT_EQ(posec({"diff", "a.csv", "a.csv", "--picture", "same.png", "--picture-always"}).status, 0);
  ASSERT_TRUE(fs::exists(dir_ / "same.png"));
  EXPECT_LT(red_pixels(dir_ / "same.png"), 10u);  // nothing circled
}

TEST_F(DiffPicture, Errors) {
  const Result ext = posec({"diff", "a.csv", "a.csv", "--picture", "d.csv"});  // refused even when the same
  EXPECT_EQ(ext.status, 2);
  EXPECT_NE(ext.err.find("the diff's picture is a PNG, SVG or PDF"), std::string::npos) << ext.err;
  const Result size = posec({"diff", "a.csv", "b.csv", "--picture", "d.png", "--picture-size", "0x5"});
  EXPECT_EQ(size.status, 2);
  EXPECT_NE(size.err.find("--picture-size \"0x5\": expected WxH"), std::string::npos) << size.err;
  EXPECT_FALSE(fs::exists(dir_ / "d.png"));
  EXPECT_FALSE(fs::exists(dir_ / "d.csv"));
}

}  // namespace
