// Messages name options by their library names; a front end shows its own names for them.
#include <gtest/gtest.h>

#include "posec/base/error.hpp"

namespace {

TEST(OptionRef, ALibraryMessageShowsLibraryNamesAndTheFrontEndItsOwn) {
  const posec::Diagnostic d =
      posec::in_file("a.bvh", "give " + posec::option_ref("trust_frame_data") + " or " + posec::option_ref("root"));
  EXPECT_EQ(d.to_string(), "a.bvh: give trust_frame_data or root");
  const posec::OptionNames flags = [](std::string_view name) { return "--" + std::string(name); };
  EXPECT_EQ(d.to_string(flags), "a.bvh: give --trust_frame_data or --root");
  EXPECT_EQ(posec::render_options("no option here", flags), "no option here");
}

}  // namespace
