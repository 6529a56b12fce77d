// `posec render`: every joint where the README's camera formulas, worked out here, put it — in the
// PNG (the joint's colour at its pixel, read back with cairo) and in the SVG (its dot's centre,
// from the path cairo wrote, within 0.5 px) — the same bytes twice and for any -j, and the errors.
#include <cairo.h>
#include <stdlib.h>

#include <array>
#include <cmath>
#include <map>
#include <regex>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

struct Point {
  double x, y, z;
};

// Every joint's rest position, as `posec compile --csv positions` gives it.
std::map<std::string, Point> positions(const std::string& csv) {
  std::map<std::string, Point> out;
  const auto rows = parse_csv(csv);
  for (std::size_t i = 1; i < rows.size(); ++i) out[rows[i][2]] = {std::stod(rows[i][3]), std::stod(rows[i][4]), std::stod(rows[i][5])};
  return out;
}

// The front view's pixel (README, "Pictures"): right = +x, up = +y; scale from the joints' box,
// fitted into the picture less 8 % margins; the box's centre at the picture's centre.
std::map<std::string, std::pair<double, double>> front_pixels(const std::map<std::string, Point>& joints, double w, double h) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& [name, p] : joints) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const double margin = 0.08 * std::min(w, h);
  const double s = std::min((w - 2 * margin) / (x1 - x0), (h - 2 * margin) / (y1 - y0));
  std::map<std::string, std::pair<double, double>> out;
  for (const auto& [name, p] : joints) out[name] = {w / 2 + s * (p.x - (x0 + x1) / 2), h / 2 - s * (p.y - (y0 + y1) / 2)};
  return out;
}

class Render : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    const Result r = posec({"compile", sample("humanoid/humanoid.skeleton.json"), "--csv", "positions", "-o", "rest.csv"});
    ASSERT_EQ(r.status, 0) << r.err;
    joints_ = positions(slurp(dir_ / "rest.csv"));
    pixels_ = front_pixels(joints_, 400, 600);
  }
  // Joints far enough from every other that no other dot or label covers their pixel.
  [[nodiscard]] bool alone(const std::string& name) const {
    for (const auto& [other, q] : pixels_) {
      if (other != name && std::hypot(q.first - pixels_.at(name).first, q.second - pixels_.at(name).second) < 8.0) return false;
    }
    return true;
  }
  std::map<std::string, Point> joints_;
  std::map<std::string, std::pair<double, double>> pixels_;
};

TEST_F(Render, PngHasEachJointsColourAtItsPixel) {
  const Result r = posec({"render", sample("humanoid/humanoid.skeleton.json"), "-o", "front.png", "--view", "front", "--size", "400x600"});
  ASSERT_EQ(r.status, 0) << r.err;
  cairo_surface_t* image = cairo_image_surface_create_from_png((dir_ / "front.png").c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_image_surface_get_width(image), 400);
  ASSERT_EQ(cairo_image_surface_get_height(image), 600);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  int checked = 0;
  for (const auto& [name, pixel] : pixels_) {
    if (!alone(name)) continue;
    const int x = static_cast<int>(std::floor(pixel.first));
    const int y = static_cast<int>(std::floor(pixel.second));
    const std::uint32_t argb = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
    const int red = static_cast<int>((argb >> 16) & 0xff), green = static_cast<int>((argb >> 8) & 0xff), blue = static_cast<int>(argb & 0xff);
    // Left joints blue (31, 120, 181), right red (214, 38, 41), the middle dark grey (64, 64, 64).
    const bool left = name.ends_with("_l");
    const bool right = name.ends_with("_r");
    if (left) {
      EXPECT_TRUE(blue > 150 && red < 60) << name << " " << red << "," << green << "," << blue;
    } else if (right) {
      EXPECT_TRUE(red > 180 && blue < 70) << name << " " << red << "," << green << "," << blue;
    } else {
      EXPECT_TRUE(red < 90 && green < 90 && blue < 90) << name << " " << red << "," << green << "," << blue;
    }
    ++checked;
  }
  EXPECT_GE(checked, 8);
  cairo_surface_destroy(image);
}

TEST_F(Render, SvgDotsCentredOnEachJointsPixel) {
  const Result r = posec({"render", sample("humanoid/humanoid.skeleton.json"), "-o", "front.svg", "--view", "front", "--size", "400x600"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = slurp(dir_ / "front.svg");
  // A dot is a filled path of curves around it (two or four as cairo writes a small or a larger
  // arc), ending at points evenly around it: its centre is their mean.
  std::vector<std::pair<double, double>> centres;
  const std::regex path(R"re(<path style="[^"]*stroke:none;[^"]*fill:rgb[^"]*" d="([^"]*)")re");
  const std::regex curve_end(R"(C [-\d.e]+ [-\d.e]+ [-\d.e]+ [-\d.e]+ ([-\d.e]+) ([-\d.e]+))");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), path); it != std::sregex_iterator(); ++it) {
    const std::string d = (*it)[1];
    double sx = 0, sy = 0;
    int ends = 0;
    for (auto c = std::sregex_iterator(d.begin(), d.end(), curve_end); c != std::sregex_iterator(); ++c, ++ends) {
      sx += std::stod((*c)[1]);
      sy += std::stod((*c)[2]);
    }
    if (ends == 2 || ends == 4) centres.emplace_back(sx / ends, sy / ends);
  }
  ASSERT_GE(centres.size(), joints_.size() - 1);  // every joint but the root, drawn as a square
  for (const auto& [name, pixel] : pixels_) {
    if (name == "hips") continue;
    double best = INFINITY;
    for (const auto& c : centres) best = std::min(best, std::hypot(c.first - pixel.first, c.second - pixel.second));
    EXPECT_LT(best, 0.5) << name;
  }
}

TEST_F(Render, SameBytesTwiceAndForAnyThreadCount) {
  for (const std::string ext : {"png", "svg", "pdf"}) {
    const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
    const std::string walk = sample("humanoid/walk.pose.csv");
    ASSERT_EQ(posec({"render", skeleton, walk, "-o", "a." + ext, "--sheet", "4x2", "--labels", "-j", "1"}).status, 0);
    ASSERT_EQ(posec({"render", skeleton, walk, "-o", "b." + ext, "--sheet", "4x2", "--labels", "-j", "4"}).status, 0);
    EXPECT_EQ(slurp(dir_ / ("a." + ext)), slurp(dir_ / ("b." + ext))) << ext;
    ASSERT_EQ(posec({"render", skeleton, walk, "-o", "c." + ext, "--frames", "0:16:5", "--mesh", "boxes", "-j", "1"}).status, 0);
    ASSERT_EQ(posec({"render", skeleton, walk, "-o", "d." + ext, "--frames", "0:16:5", "--mesh", "boxes", "-j", "3"}).status, 0);
    EXPECT_EQ(slurp(dir_ / ("c." + ext)), slurp(dir_ / ("d." + ext))) << ext << " with boxes";
  }
}

TEST_F(Render, EveryModeWrites) {
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {"--view", "top"}, {"--view", "left", "--frame", "15"}, {"--frames", "0:16:3", "--trail", "foot_l,foot_r"},
           {"--sheet", "2x2", "--background", "none"}, {"--view", "back", "--up", "z"}}) {
    std::vector<std::string> args = {"render", skeleton, walk, "-o", "out.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = posec(args);
    EXPECT_EQ(r.status, 0) << extra.front() << ": " << r.err;
  }
}

// Two boxes seen from the front: a small one near the camera on a joint named for the left (drawn
// bluish), a large one behind it on a joint named for the right (reddish), the near one first in
// the skeleton so that drawing order alone would bury it. The near box shows where they overlap —
// in the PNG by its depth buffer, in the SVG by the far box's triangles coming first.
TEST_F(Render, TheNearerBoxHidesTheFartherOne) {
  write_file(dir_ / "boxes.skeleton.json", R"({"format": "posec-skeleton", "version": 1, "name": "boxes",
    "units": {"length": "m", "angle": "deg"},
    "joints": [
      {"name": "near_l", "type": "fixed", "offset": [0, 0, 0], "box": {"min": [-0.3, -0.3, 0.5], "max": [0.3, 0.3, 0.7]}},
      {"name": "far_r", "parent": "near_l", "type": "fixed", "offset": [0, 0, 0], "box": {"min": [-1, -1, -1], "max": [1, 1, -0.5]}}]})");
  ASSERT_EQ(posec({"render", "boxes.skeleton.json", "-o", "boxes.png", "--view", "front", "--size", "400x400", "--mesh", "boxes"}).status, 0);
  cairo_surface_t* png = cairo_image_surface_create_from_png((dir_ / "boxes.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  const auto rgb = [&](int x, int y) {
    const unsigned char* p = cairo_image_surface_get_data(png) + y * cairo_image_surface_get_stride(png) + 4 * x;
    return std::array<int, 3>{p[2], p[1], p[0]};
  };
  // 400 px less 8 % margins over the 2 m wide box: 168 px per metre about the centre (200, 200).
  const auto near_pixel = rgb(200 + 30, 200 - 30);  // inside the near box (±50 px), off the root's square
  const auto far_pixel = rgb(200 + 120, 200 - 120);
  cairo_surface_destroy(png);
  EXPECT_GT(near_pixel[2], near_pixel[0]) << "near box not on top";
  EXPECT_GT(far_pixel[0], far_pixel[2]) << "far box not drawn";

  ASSERT_EQ(posec({"render", "boxes.skeleton.json", "-o", "boxes.svg", "--view", "front", "--mesh", "boxes"}).status, 0);
  // Each box's faces are filled in their own tint: the last filled triangle is the near box's.
  const std::string svg = slurp(dir_ / "boxes.svg");
  // (The mesh's triangles are the filled paths stroked 0.5 wide; the skeleton's dots come after.)
  const std::regex fill(R"(fill:rgb\(([0-9.]+)%, ?([0-9.]+)%, ?([0-9.]+)%\);fill-opacity:1;stroke-width:0.5;)");
  std::vector<std::array<double, 3>> fills;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), fill); it != std::sregex_iterator(); ++it) {
    fills.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])});
  }
  ASSERT_GE(fills.size(), 8u);  // the faces towards and away from the camera; the others are edge-on
  std::size_t last_red = 0, first_blue = SIZE_MAX;
  for (std::size_t i = 0; i < fills.size(); ++i) {
    if (fills[i][0] > fills[i][2] + 5) last_red = i;
    if (fills[i][2] > fills[i][0] + 5) first_blue = std::min(first_blue, i);
  }
  EXPECT_LT(last_red, first_blue) << "a far triangle is filled after a near one";
}

// A fontconfig that knows no fonts stands for a machine without fonts-dejavu-core.
TEST_F(Render, AMissingFontIsSaidOnce) {
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const Result installed = posec({"render", skeleton, "-o", "f.png", "--sheet", "2x2", "--labels"});
  ASSERT_EQ(installed.status, 0);
  EXPECT_EQ(installed.err.find("is not installed"), std::string::npos) << installed.err;
  write_file(dir_ / "fonts.conf", "<?xml version=\"1.0\"?>\n<fontconfig><dir>/nonexistent</dir><cachedir>" +
                                      (dir_ / "fc-cache").string() + "</cachedir></fontconfig>\n");
  ::setenv("FONTCONFIG_FILE", (dir_ / "fonts.conf").c_str(), 1);
  const Result missing = posec({"render", skeleton, "-o", "nf.png", "--sheet", "2x2", "--labels"});
  ::unsetenv("FONTCONFIG_FILE");
  EXPECT_EQ(missing.status, 0) << missing.err;
  const std::string warning = "the pictures' font, DejaVu Sans, is not installed (Debian: fonts-dejavu-core)";
  const std::size_t first = missing.err.find(warning);
  EXPECT_NE(first, std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find(warning, first + 1), std::string::npos) << "said more than once: " << missing.err;
}

TEST_F(Render, Errors) {
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  expect_errors({"render", skeleton, walk, "-o", "out.png"}, {
      {{"--size", "0x10"}, "--size \"0x10\": expected WxH, two whole numbers from 1 to 16384"},
      {{"--size", "20000x10"}, "--size \"20000x10\": expected WxH"},
      {{"--frame", "16"}, "--frame 16: the clip has 16 frames (0 to 15)"},
      {{"--frames", "20:30"}, "--frames: no frame of the clip's 16 in the range"},
      {{"--trail", "foot_x"}, "--trail \"foot_x\": no such joint in the skeleton (did you mean \"foot_l\"?)"},
      {{"--background", "red"}, "--background \"red\": expected #rrggbb or none"},
      {{"--mesh", "cubes"}, "--mesh: cubes not in {auto,boxes,none}"},
  }, {"out.png"});

  write_file(dir_ / "bare.skeleton.json", R"({"format": "posec-skeleton", "version": 1, "name": "bare",
    "units": {"length": "m", "angle": "deg"}, "joints": [{"name": "root", "type": "fixed", "offset": [0, 0, 0]}]})");
  const Result boxes = posec({"render", "bare.skeleton.json", "-o", "out.png", "--mesh", "boxes"});
  EXPECT_EQ(boxes.status, 2);
  EXPECT_NE(boxes.err.find("--mesh boxes: no joint of the skeleton has a box"), std::string::npos) << boxes.err;
  const Result r = posec({"render", skeleton, "-o", "out.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("posec render writes pictures: name the file .png, .svg or .pdf"), std::string::npos) << r.err;
  // A picture read as an input is named for what it is.
  ASSERT_EQ(posec({"render", skeleton, "-o", "p.png"}).status, 0);
  const Result input = posec({"compile", "p.png", "-o", "x.csv"});
  EXPECT_EQ(input.status, 2);
  EXPECT_NE(input.err.find("a PNG picture"), std::string::npos) << input.err;
}

}  // namespace

namespace {

using namespace posec_test;

// Pixels of two PNGs of one size that differ by more than a little in some channel.
std::size_t differing_pixels(const fs::path& a, const fs::path& b, int& width, int& height) {
  cairo_surface_t* x = cairo_image_surface_create_from_png(a.c_str());
  cairo_surface_t* y = cairo_image_surface_create_from_png(b.c_str());
  std::size_t differ = SIZE_MAX;
  width = cairo_image_surface_get_width(x);
  height = cairo_image_surface_get_height(x);
  if (cairo_surface_status(x) == CAIRO_STATUS_SUCCESS && cairo_surface_status(y) == CAIRO_STATUS_SUCCESS &&
      width == cairo_image_surface_get_width(y) && height == cairo_image_surface_get_height(y)) {
    differ = 0;
    for (int row = 0; row < height; ++row) {
      const unsigned char* p = cairo_image_surface_get_data(x) + row * cairo_image_surface_get_stride(x);
      const unsigned char* q = cairo_image_surface_get_data(y) + row * cairo_image_surface_get_stride(y);
      for (int i = 0; i < 4 * width; i += 4) {
        bool same = true;
        for (int c = 0; c < 4; ++c) same = same && std::abs(p[i + c] - q[i + c]) <= 16;
        differ += same ? 0 : 1;
      }
    }
  }
  cairo_surface_destroy(x);
  cairo_surface_destroy(y);
  return differ;
}

// The golden pictures of tests/expected/pictures (each looked at and described in
// tests/expected/README.md), drawn again: at most 0.5 % of their pixels may differ (a cairo or
// pixman of another version antialiases edges a little otherwise).
TEST_F(Cli, RenderMatchesTheGoldenPictures) {
  const fs::path golden = kSource / "tests/expected/pictures";
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  std::vector<std::pair<std::string, std::vector<std::string>>> cases;
  for (const char* view : {"front", "back", "left", "right", "top", "persp"}) {
    cases.push_back({std::string("walk_") + view + ".png", {"--view", view, "--frame", "4", "--size", "240x240"}});
  }
  cases.push_back({"walk_sheet.png", {"--sheet", "4x2", "--size", "640x320"}});
  cases.push_back({"walk_boxes.png", {"--mesh", "boxes", "--frame", "4", "--size", "240x240"}});
  cases.push_back({"walk_boxes_overlay.png", {"--mesh", "boxes", "--frames", "0:16:5", "--view", "left", "--size", "240x240"}});
  for (const auto& [name, options] : cases) {
    std::vector<std::string> args = {"render", skeleton, walk, "-o", name};
    args.insert(args.end(), options.begin(), options.end());
    ASSERT_EQ(posec(args).status, 0) << name;
    int width = 0, height = 0;
    const std::size_t differ = differing_pixels(golden / name, dir_ / name, width, height);
    ASSERT_NE(differ, SIZE_MAX) << name << ": not a PNG of the golden's size";
    EXPECT_LE(differ, static_cast<std::size_t>(width) * static_cast<std::size_t>(height) / 200) << name;
  }
}

}  // namespace
