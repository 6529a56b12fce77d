// Rename maps: pairs in the file's order, the header, quoting, comments, and each error at its
// line and column.
#include <gtest/gtest.h>

#include <string>

#include "posec/base/error.hpp"
#include "posec/formats/rename_map.hpp"

namespace posec {
namespace {

using Pairs = std::vector<std::pair<std::string, std::string>>;

std::string error_of(const std::string& text) {
  try {
    (void)read_rename_map(text, "map.csv");
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "read_rename_map did not throw for: " << text;
  return {};
}

TEST(RenameMap, ReadsPairsInOrder) {
  EXPECT_EQ(read_rename_map("old,new\nmixamorig:Hips,Hips\n  Spine , Torso \n", "map.csv"),
            (Pairs{{"mixamorig:Hips", "Hips"}, {"Spine", "Torso"}}));
  // No header; CRLF; a byte order mark; comments and blank lines; quoted fields.
  EXPECT_EQ(read_rename_map("\xEF\xBB\xBF# bones\r\n\r\nA,B\r\n   # more\n\"x, y\",\"say \"\"hi\"\"\"\n \" s \" ,t", "map.csv"),
            (Pairs{{"A", "B"}, {"x, y", "say \"hi\""}, {" s ", "t"}}));
  // "old,new" after the first pair is a pair like any other.
  EXPECT_EQ(read_rename_map("a,b\nold,new\n", "map.csv"), (Pairs{{"a", "b"}, {"old", "new"}}));
  EXPECT_TRUE(read_rename_map("", "map.csv").empty());
  EXPECT_TRUE(read_rename_map("old,new\n", "map.csv").empty());
}

TEST(RenameMap, ErrorsSayWhere) {
  EXPECT_EQ(error_of("a,b\nc\n"), "map.csv:2:2: expected two fields, old name and new name; got 1");
  EXPECT_EQ(error_of("a,b,c\n"), "map.csv:1:5: expected two fields, old name and new name; got 3");
  EXPECT_EQ(error_of("a,b\n , x\n"), "map.csv:2:2: the old name is empty");
  EXPECT_EQ(error_of("a,\n"), "map.csv:1:3: the new name is empty");
  EXPECT_EQ(error_of("a,\"b\n"), "map.csv:1:3: unterminated quoted field");
  EXPECT_EQ(error_of("\"a\"x,b\n"), "map.csv:1:4: unexpected character after a quoted field");
  EXPECT_EQ(error_of("# c\na,b\nc,d\na,e\n"), "map.csv:4:1: joint \"a\" is renamed already on line 2");
}

}  // namespace
}  // namespace posec
