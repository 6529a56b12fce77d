// Helpers shared by the unit tests: paths into the source tree and reading files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace posec::test {

[[nodiscard]] std::filesystem::path source_dir();
[[nodiscard]] std::string read_text(const std::filesystem::path& path);
// The real mocap folder: $POSEC_TEST_DATA, else ../shared/data/bvh beside the source tree. Empty
// when it is absent (tests then skip, never pass).
[[nodiscard]] std::filesystem::path bvh_data_dir();
[[nodiscard]] std::vector<std::filesystem::path> bvh_data_files();

}  // namespace posec::test
