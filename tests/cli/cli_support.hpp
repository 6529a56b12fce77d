// The CLI tests' fixture: runs the built `posec` in a scratch folder of its own, as a user would,
// and keeps its exit status, standard output and standard error.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace posec_test {

namespace fs = std::filesystem;

inline const fs::path kSource = POSEC_SOURCE_DIR;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string quote(const std::string& arg) {
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("posec-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs posec in the scratch folder with the given arguments and standard input.
  Result posec(const std::vector<std::string>& args, const std::string& input = "") {
    write_file(dir_ / "stdin.txt", input);
    std::string command = "cd " + quote(dir_.string()) + " && " + quote(POSEC_BINARY);
    for (const std::string& arg : args) command += " " + quote(arg);
    command += " < stdin.txt > stdout.txt 2> stderr.txt";
    const int raw = std::system(command.c_str());
    Result run;
    run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    run.out = slurp(dir_ / "stdout.txt");
    run.err = slurp(dir_ / "stderr.txt");
    fs::remove(dir_ / "stdin.txt");
    fs::remove(dir_ / "stdout.txt");
    fs::remove(dir_ / "stderr.txt");
    return run;
  }

  // Files the scratch folder holds (temporaries included), for "nothing left behind" checks.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

inline std::string sample(const std::string& relative) { return (kSource / "samples" / relative).string(); }

inline std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, ',')) row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

// The real mocap files (../shared/data/bvh beside the checkout, or $POSEC_TEST_DATA); empty when
// the folder is absent, for tests that then skip.
inline std::vector<fs::path> real_bvh_files() {
  const char* env = std::getenv("POSEC_TEST_DATA");
  const fs::path dir = env != nullptr && *env != '\0' ? fs::path(env) : kSource / ".." / "shared" / "data" / "bvh";
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace posec_test
