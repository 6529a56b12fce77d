// DoF limits over a clip: clamp, warn, error and ignore (posec::apply_limits).
#include <gtest/gtest.h>

#include <cstddef>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/model/limits.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace {


void collect(void* context, const std::string& message) {
  static_cast<std::vector<std::string>*>(context)->push_back(message);
}

struct Captured {
  std::vector<std::string> messages;
  posec::Warnings warnings() { return posec::Warnings{&collect, &messages}; }
};

// shoulder: ball "xyz" with rz in [-45°, 170°]; elbow: hinge in [0°, 150°]; wrist: universal
// without limits; slide: prismatic with t in [-0.5, 0.25] (a length, not converted).
posec::Skeleton make_arm() {
  return posec::read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "name": "arm",
    "units": {"length": "m", "angle": "deg"},
    "joints": [
      {"name": "shoulder", "type": "ball", "rotation": "xyz", "offset": [0, 1.4, 0],
       "limits": {"rz": [-45, 170]}},
      {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "x",
       "offset": [0, -0.3, 0], "limits": {"angle": [0, 150]}, "rest": {"angle": 10}},
      {"name": "wrist", "parent": "elbow", "type": "universal", "axes": "xy"},
      {"name": "slide", "parent": "wrist", "type": "prismatic", "axis": "y",
       "limits": {"t": [-0.5, 0.25]}}
    ]})",
                                   "arm.skeleton.json");
}

struct Indices {
  std::size_t rx, ry, rz, elbow, wx, wy, slide;
};

Indices indices(const posec::Skeleton& s) {
  return Indices{*s.find_dof("shoulder.rx"), *s.find_dof("shoulder.ry"),
                 *s.find_dof("shoulder.rz"), *s.find_dof("elbow.angle"),
                 *s.find_dof("wrist.rx"),    *s.find_dof("wrist.ry"),
                 *s.find_dof("slide.t")};
}

// 20 frames: elbow above 150° in 3 frames and below 0° in 2 (5 in all), shoulder.rz below −45° in
// 13 frames, slide.t above 0.25 in 1 frame; the wrist (no limits) far out everywhere.
posec::Clip make_clip(const posec::Skeleton& s) {
  const Indices ix = indices(s);
  posec::Clip clip;
  clip.dof_count = s.dof_count();
  for (std::size_t f = 0; f < 20; ++f) {
    auto row = clip.append_frame(s.rest_pose());
    row[ix.rx] = 400.0;  // no limits on rx
    row[ix.ry] = -3.0;
    row[ix.rz] = (f < 13 ? -60.0 : 30.0);
    row[ix.elbow] = 90.0;
    row[ix.wx] = 10.0;
    row[ix.wy] = -10.0;
    row[ix.slide] = 0.1;
  }
  clip.frame(4)[ix.elbow] = 151.0;
  clip.frame(9)[ix.elbow] = 200.0;
  clip.frame(19)[ix.elbow] = 1000.0;
  clip.frame(0)[ix.elbow] = -5.0;
  clip.frame(11)[ix.elbow] = -0.001;
  clip.frame(7)[ix.slide] = 0.3;
  return clip;
}

// Whether `text` holds `number` as a whole number (not part of a longer number).
bool has_count(const std::string& text, int number) {
  const std::regex pattern("(^|[^0-9.])" + std::to_string(number) + "([^0-9.]|$)");
  return std::regex_search(text, pattern);
}

std::vector<std::string> messages_naming(const std::vector<std::string>& messages,
                                         const std::string& name) {
  std::vector<std::string> found;
  for (const auto& m : messages) {
    if (m.find(name) != std::string::npos) found.push_back(m);
  }
  return found;
}

std::string joined(const std::vector<std::string>& messages) {
  std::string out;
  for (const auto& m : messages) out += "\n  " + m;
  return out;
}

TEST(LimitsPolicy, Parse) {
  EXPECT_EQ(posec::parse_limit_policy("clamp"), posec::LimitPolicy::Clamp);
  EXPECT_EQ(posec::parse_limit_policy("warn"), posec::LimitPolicy::Warn);
  EXPECT_EQ(posec::parse_limit_policy("error"), posec::LimitPolicy::Error);
  EXPECT_EQ(posec::parse_limit_policy("ignore"), posec::LimitPolicy::Ignore);
  EXPECT_FALSE(posec::parse_limit_policy("clip").has_value());
  EXPECT_FALSE(posec::parse_limit_policy("").has_value());
}

TEST(LimitsSkeleton, LimitsAreInTheFilesUnits) {
  const auto s = make_arm();
  const Indices ix = indices(s);
  ASSERT_TRUE(s.dofs()[ix.elbow].limits.has_value());
  EXPECT_EQ(s.dofs()[ix.elbow].limits->min, 0.0);
  EXPECT_EQ(s.dofs()[ix.elbow].limits->max, 150.0);
  ASSERT_TRUE(s.dofs()[ix.rz].limits.has_value());
  EXPECT_EQ(s.dofs()[ix.rz].limits->min, -45.0);
  EXPECT_EQ(s.dofs()[ix.rz].limits->max, 170.0);
  ASSERT_TRUE(s.dofs()[ix.slide].limits.has_value());
  EXPECT_EQ(s.dofs()[ix.slide].limits->min, -0.5);
  EXPECT_EQ(s.dofs()[ix.slide].limits->max, 0.25);
  EXPECT_FALSE(s.dofs()[ix.rx].limits.has_value());
  EXPECT_FALSE(s.dofs()[ix.wx].limits.has_value());
}

TEST(LimitsClamp, ClampsValuesAndWarnsOncePerDofWithFrameCount) {
  const auto s = make_arm();
  const Indices ix = indices(s);
  auto clip = make_clip(s);
  const auto original = clip;
  Captured captured;
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "walk.pose.json", captured.warnings());

  const double elbow_max = s.dofs()[ix.elbow].limits->max;
  const double rz_min = s.dofs()[ix.rz].limits->min;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    SCOPED_TRACE(::testing::Message() << "frame " << f);
    const auto row = clip.frame(f);
    const auto before = original.frame(f);
    // Out of range: clamped to the bound.
    if (f == 4 || f == 9 || f == 19) {
      EXPECT_EQ(row[ix.elbow], elbow_max);
    } else if (f == 0 || f == 11) {
      EXPECT_EQ(row[ix.elbow], 0.0);
    } else {
      EXPECT_EQ(row[ix.elbow], before[ix.elbow]);
    }
    EXPECT_EQ(row[ix.rz], f < 13 ? rz_min : before[ix.rz]);
    EXPECT_EQ(row[ix.slide], f == 7 ? 0.25 : before[ix.slide]);
    // DoFs without limits are untouched.
    EXPECT_EQ(row[ix.rx], before[ix.rx]);
    EXPECT_EQ(row[ix.ry], before[ix.ry]);
    EXPECT_EQ(row[ix.wx], before[ix.wx]);
    EXPECT_EQ(row[ix.wy], before[ix.wy]);
  }

  // One warning per clamped DoF, each with its frame count.
  EXPECT_EQ(captured.messages.size(), 3U) << joined(captured.messages);
  const auto elbow = messages_naming(captured.messages, "elbow.angle");
  ASSERT_EQ(elbow.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(elbow[0], 5)) << elbow[0];
  const auto rz = messages_naming(captured.messages, "shoulder.rz");
  ASSERT_EQ(rz.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(rz[0], 13)) << rz[0];
  const auto slide = messages_naming(captured.messages, "slide.t");
  ASSERT_EQ(slide.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(slide[0], 1)) << slide[0];
  EXPECT_TRUE(messages_naming(captured.messages, "wrist").empty()) << joined(captured.messages);
  EXPECT_TRUE(messages_naming(captured.messages, "shoulder.rx").empty())
      << joined(captured.messages);
}

TEST(LimitsClamp, SecondPassFindsNothing) {
  const auto s = make_arm();
  auto clip = make_clip(s);
  Captured first;
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "walk.pose.json", first.warnings());
  EXPECT_FALSE(first.messages.empty());
  const auto clamped = clip.values;
  Captured second;
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "walk.pose.json", second.warnings());
  EXPECT_TRUE(second.messages.empty()) << joined(second.messages);
  EXPECT_EQ(clip.values, clamped);
}

TEST(LimitsClamp, ValuesOnTheBoundsAreInside) {
  const auto s = make_arm();
  const Indices ix = indices(s);
  posec::Clip clip;
  clip.dof_count = s.dof_count();
  auto row0 = clip.append_frame(s.rest_pose());
  row0[ix.elbow] = s.dofs()[ix.elbow].limits->min;
  row0[ix.rz] = s.dofs()[ix.rz].limits->max;
  auto row1 = clip.append_frame(s.rest_pose());
  row1[ix.elbow] = s.dofs()[ix.elbow].limits->max;
  row1[ix.slide] = -0.5;
  const auto before = clip.values;
  Captured captured;
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "p.json", captured.warnings());
  EXPECT_TRUE(captured.messages.empty()) << joined(captured.messages);
  EXPECT_EQ(clip.values, before);
}

TEST(LimitsClamp, InRangeClipIsUnchangedAndSilent) {
  const auto s = make_arm();
  posec::Clip clip;
  clip.dof_count = s.dof_count();
  for (int f = 0; f < 5; ++f) clip.append_frame(s.rest_pose());
  const auto before = clip.values;
  Captured captured;
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "p.json", captured.warnings());
  EXPECT_TRUE(captured.messages.empty()) << joined(captured.messages);
  EXPECT_EQ(clip.values, before);
}

TEST(LimitsClamp, NullSinkIsAllowed) {
  const auto s = make_arm();
  const Indices ix = indices(s);
  auto clip = make_clip(s);
  posec::apply_limits(s, clip, posec::LimitPolicy::Clamp, "p.json", posec::Warnings{});
  EXPECT_EQ(clip.frame(9)[ix.elbow], s.dofs()[ix.elbow].limits->max);
}

TEST(LimitsWarn, LeavesValuesAndWarnsOncePerDof) {
  const auto s = make_arm();
  auto clip = make_clip(s);
  const auto before = clip.values;
  Captured captured;
  posec::apply_limits(s, clip, posec::LimitPolicy::Warn, "walk.pose.json", captured.warnings());
  EXPECT_EQ(clip.values, before);
  EXPECT_EQ(captured.messages.size(), 3U) << joined(captured.messages);
  const auto elbow = messages_naming(captured.messages, "elbow.angle");
  ASSERT_EQ(elbow.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(elbow[0], 5)) << elbow[0];
  const auto rz = messages_naming(captured.messages, "shoulder.rz");
  ASSERT_EQ(rz.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(rz[0], 13)) << rz[0];
  const auto slide = messages_naming(captured.messages, "slide.t");
  ASSERT_EQ(slide.size(), 1U) << joined(captured.messages);
  EXPECT_TRUE(has_count(slide[0], 1)) << slide[0];
}

TEST(LimitsError, ThrowsInputErrorNamingTheDof) {
  const auto s = make_arm();
  const Indices ix = indices(s);
  posec::Clip clip;
  clip.dof_count = s.dof_count();
  for (int f = 0; f < 6; ++f) clip.append_frame(s.rest_pose());
  clip.frame(3)[ix.elbow] = 170.0;
  Captured captured;
  try {
    posec::apply_limits(s, clip, posec::LimitPolicy::Error, "walk.pose.json", captured.warnings());
    FAIL() << "expected posec::InputError";
  } catch (const posec::InputError& e) {
    std::string text = e.what();
    for (const auto& d : e.diagnostics()) text += "\n" + d.to_string();
    EXPECT_FALSE(e.diagnostics().empty());
    EXPECT_NE(text.find("elbow.angle"), std::string::npos) << text;
    EXPECT_NE(text.find("walk.pose.json"), std::string::npos) << text;
  }
}

TEST(LimitsError, InRangeClipDoesNotThrow) {
  const auto s = make_arm();
  posec::Clip clip;
  clip.dof_count = s.dof_count();
  for (int f = 0; f < 3; ++f) clip.append_frame(s.rest_pose());
  const auto before = clip.values;
  Captured captured;
  EXPECT_NO_THROW(posec::apply_limits(s, clip, posec::LimitPolicy::Error, "p.json",
                                      captured.warnings()));
  EXPECT_EQ(clip.values, before);
  EXPECT_TRUE(captured.messages.empty());
}

TEST(LimitsError, ThrowsForAnyOutOfRangeClip) {
  const auto s = make_arm();
  auto clip = make_clip(s);
  Captured captured;
  EXPECT_THROW(posec::apply_limits(s, clip, posec::LimitPolicy::Error, "walk.pose.json",
                                   captured.warnings()),
               posec::InputError);
}

TEST(LimitsIgnore, DoesNothing) {
  const auto s = make_arm();
  auto clip = make_clip(s);
  const auto before = clip.values;
  Captured captured;
  EXPECT_NO_THROW(posec::apply_limits(s, clip, posec::LimitPolicy::Ignore, "walk.pose.json",
                                      captured.warnings()));
  EXPECT_EQ(clip.values, before);
  EXPECT_TRUE(captured.messages.empty()) << joined(captured.messages);
}

}  // namespace
