#include "unit/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <unistd.h>

namespace posec::test {

std::filesystem::path source_dir() { return POSEC_SOURCE_DIR; }

ScratchDir::ScratchDir(const std::string& prefix)
    : dir_(std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
  std::filesystem::create_directories(dir_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::string ScratchDir::write(const std::string& name, const std::string& text) const {
  const std::filesystem::path file = dir_ / name;
  std::ofstream(file, std::ios::binary) << text;
  return file.string();
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[v & 63] : '=';
  }
  return out;
}

std::string floats(std::initializer_list<float> values) {
  std::string bytes(values.size() * 4, '\0');
  std::size_t i = 0;
  for (float v : values) std::memcpy(bytes.data() + 4 * i++, &v, 4);
  return bytes;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string>& cells = rows.emplace_back();
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
  }
  return rows;
}

std::filesystem::path bvh_data_dir() {
  const char* env = std::getenv("POSEC_TEST_DATA");
  const std::filesystem::path dir = env != nullptr && *env != '\0'
                                        ? std::filesystem::path(env)
                                        : source_dir() / ".." / "shared" / "data" / "bvh";
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path();
}

std::vector<std::filesystem::path> bvh_data_files() {
  std::vector<std::filesystem::path> files;
  const auto dir = bvh_data_dir();
  if (dir.empty()) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<double> random_pose(const posec::Skeleton& skeleton, std::mt19937_64& rng) {
  std::vector<double> phi(skeleton.dof_count());
  const double turn = skeleton.angle_unit() == posec::AngleUnit::Degree ? 180.0 : std::numbers::pi;
  for (std::size_t d = 0; d < phi.size(); ++d) {
    const posec::Dof& dof = skeleton.dofs()[d];
    double lo = -1.0;
    double hi = 1.0;
    if (dof.limits) {
      lo = dof.limits->min;
      hi = dof.limits->max;
    } else if (dof.kind == posec::DofKind::Angle) {
      lo = -turn;
      hi = turn;
    } else if (dof.kind == posec::DofKind::Scale) {
      lo = 0.5;
      hi = 2.0;
    } else if (dof.kind == posec::DofKind::Shear) {
      lo = -0.5;
      hi = 0.5;
    }
    phi[d] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return phi;
}


void expect_same_bits(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (got[i] != want[i] || std::signbit(got[i]) != std::signbit(want[i])) {
      ADD_FAILURE() << what << ": value " << i << " is " << got[i] << ", serially " << want[i];
      return;
    }
  }
}

}  // namespace posec::test
