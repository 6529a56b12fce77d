// The CLI tests' fixture: runs the built `posec` in a scratch folder of its own, as a user would,
// and keeps its exit status, standard output and standard error.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <initializer_list>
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
    // A parameterised test's name holds a slash.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("posec-cli-" + std::to_string(::getpid()) + "-" + name);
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

  // A bad command line and the message its error must hold.
  struct ErrorCase {
    std::vector<std::string> args;
    const char* message;
  };
  // Runs `command` followed by each case's args: exit status 2, the message on standard error, and
  // none of `outputs` (names in the scratch folder) written.
  void expect_errors(const std::vector<std::string>& command, std::initializer_list<ErrorCase> cases,
                     std::initializer_list<const char*> outputs) {
    for (const ErrorCase& c : cases) {
      std::vector<std::string> args = command;
      args.insert(args.end(), c.args.begin(), c.args.end());
      const Result r = posec(args);
      EXPECT_EQ(r.status, 2) << c.message;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
      for (const char* output : outputs) EXPECT_FALSE(fs::exists(dir_ / output)) << c.message;
    }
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

// The real mocap folder: ../shared/data/bvh beside the checkout, or $POSEC_TEST_DATA.
inline fs::path real_bvh_dir() {
  const char* env = std::getenv("POSEC_TEST_DATA");
  return env != nullptr && *env != '\0' ? fs::path(env) : kSource / ".." / "shared" / "data" / "bvh";
}

// Its BVH files; empty when the folder is absent, for tests that then skip.
inline std::vector<fs::path> real_bvh_files() {
  std::vector<fs::path> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(real_bvh_dir(), error)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The real files' names, or one empty name when there are none, for a test parameterised over them
// (one ctest test a file, so that they run side by side) that then reports itself skipped.
inline std::vector<std::string> real_bvh_names_or_none() {
  std::vector<std::string> names;
  for (const fs::path& file : real_bvh_files()) names.push_back(file.filename().string());
  if (names.empty()) names.emplace_back();
  return names;
}

// A test name for a file name: its letters and digits.
inline std::string test_name_of(const std::string& file) {
  std::string name;
  for (char c : file.substr(0, file.rfind('.'))) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name.empty() ? "none" : name;
}

}  // namespace posec_test
