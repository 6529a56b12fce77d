// Helpers shared by the unit tests: paths into the source tree and reading files.
#pragma once

#include <filesystem>
#include <string>

namespace posec::test {

[[nodiscard]] std::filesystem::path source_dir();
[[nodiscard]] std::string read_text(const std::filesystem::path& path);

}  // namespace posec::test
