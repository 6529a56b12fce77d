// Helpers shared by the unit tests: paths into the source tree and reading files.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "posec/model/skeleton.hpp"

namespace posec::test {

[[nodiscard]] std::filesystem::path source_dir();

// A pose within limits; DoFs without limits in ranges where every channel stays well defined
// (angles within a half turn either way, scales 0.5 to 2, shears ±0.5, the rest ±1).
[[nodiscard]] std::vector<double> random_pose(const posec::Skeleton& skeleton, std::mt19937_64& rng);
[[nodiscard]] std::string read_text(const std::filesystem::path& path);
// The rows of a CSV posec writes (no quoted fields), split at commas, the header line left out.
[[nodiscard]] std::vector<std::vector<std::string>> csv_rows(const std::string& text);
// Bytes as a data URI's base64, and floats as their little-endian bytes: for hand-made glTF files.
[[nodiscard]] std::string base64(const std::string& bytes);
[[nodiscard]] std::string floats(std::initializer_list<float> values);
// The real mocap folder: $POSEC_TEST_DATA, else ../shared/data/bvh beside the source tree. Empty
// when it is absent (tests then skip, never pass).
[[nodiscard]] std::filesystem::path bvh_data_dir();
[[nodiscard]] std::vector<std::filesystem::path> bvh_data_files();

// Adds a failure, naming `what` and the first value that differs, unless `got` is `want` bit for
// bit (a zero's sign included; NaN is not expected).
void expect_same_bits(const std::vector<double>& got, const std::vector<double>& want, const std::string& what);

// A folder of the running test's own (prefix, process id, test name), removed with it.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }
  // Writes `text` to the file `name` in it, byte for byte; returns the file's path.
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace posec::test
