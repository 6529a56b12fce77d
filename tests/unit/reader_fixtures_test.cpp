// Every fixture under tests/fixtures: valid ones read, invalid ones fail at the location their
// expected.tsv gives (a JSON pointer, or LINE:COL for syntax errors).
#include <gtest/gtest.h>

#include <fstream>

#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

struct Expectation {
  std::string file;
  std::string location;
};

std::vector<Expectation> read_manifest(const fs::path& folder) {
  std::vector<Expectation> out;
  std::ifstream in(folder / "expected.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto tab = line.find('\t');
    out.push_back({line.substr(0, tab), tab == std::string::npos ? "" : line.substr(tab + 1)});
  }
  return out;
}

bool matches(const Diagnostic& d, const std::string& location) {
  const auto colon = location.find(':');
  if (!location.empty() && location[0] != '/' && colon != std::string::npos) {
    return d.line == std::stoul(location.substr(0, colon)) &&
           d.column == std::stoul(location.substr(colon + 1));
  }
  return d.has_pointer && d.pointer == location;
}

std::string describe(const InputError& e) { return e.what(); }

Skeleton pose_skeleton() {
  const fs::path path = test::source_dir() / "tests/fixtures/pose/skeleton.json";
  return read_skeleton_json(test::read_text(path), path.string());
}

template <typename Read>
void expect_failures(const fs::path& folder, Read read) {
  const auto manifest = read_manifest(folder);
  ASSERT_FALSE(manifest.empty()) << folder;
  for (const Expectation& expected : manifest) {
    SCOPED_TRACE(expected.file);
    const fs::path path = folder / expected.file;
    const std::string text = test::read_text(path);
    try {
      read(text, expected.file);
      ADD_FAILURE() << expected.file << " was accepted";
    } catch (const InputError& e) {
      bool found = false;
      for (const Diagnostic& d : e.diagnostics()) {
        found |= matches(d, expected.location);
        EXPECT_EQ(d.file, expected.file) << "every diagnostic names the file";
        EXPECT_FALSE(d.message.empty());
      }
      EXPECT_TRUE(found) << "expected a problem at \"" << expected.location << "\", got:\n"
                         << describe(e);
    }
  }
}

TEST(ReaderFixtures, InvalidSkeletonsFailWhereExpected) {
  for (const char* kind : {"structural", "semantic"}) {
    expect_failures(test::source_dir() / "tests/fixtures/skeleton/invalid" / kind,
                    [](const std::string& text, const std::string& name) {
                      (void)read_skeleton_json(text, name);
                    });
  }
}

TEST(ReaderFixtures, InvalidPosesFailWhereExpected) {
  const Skeleton skeleton = pose_skeleton();
  for (const char* kind : {"structural", "semantic"}) {
    expect_failures(test::source_dir() / "tests/fixtures/pose/invalid" / kind,
                    [&](const std::string& text, const std::string& name) {
                      (void)read_pose_json(text, name, skeleton, {}, {});
                    });
  }
}

TEST(ReaderFixtures, ValidFilesRead) {
  for (const auto& entry : fs::directory_iterator(test::source_dir() / "tests/fixtures/skeleton/valid")) {
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW((void)read_skeleton_json(test::read_text(entry.path()), entry.path().string()));
  }
  const Skeleton skeleton = pose_skeleton();
  for (const auto& entry : fs::directory_iterator(test::source_dir() / "tests/fixtures/pose/valid")) {
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW((void)read_pose_json(test::read_text(entry.path()), entry.path().string(),
                                         skeleton, {}, {}));
  }
  for (const auto& entry : fs::recursive_directory_iterator(test::source_dir() / "samples")) {
    if (entry.path().string().ends_with(".skeleton.json")) {
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW((void)read_skeleton_json(test::read_text(entry.path()), entry.path().string()));
    }
  }
}

}  // namespace
}  // namespace posec
