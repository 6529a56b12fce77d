// Outputs that appear whole or not at all: temporary file in the target's folder, then rename(2).
#include "posec/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "posec/error.hpp"

namespace posec {

namespace {
constexpr std::size_t kBufferSize = 1 << 20;

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  buffer_.reserve(kBufferSize);
  if (path_ == "-") {
    to_stdout_ = true;
    file_ = stdout;
    return;
  }
  std::string pattern = folder_of(path_) + "/." + base_of(path_) + ".posec-XXXXXX";
  const int fd = mkstemp(pattern.data());
  if (fd < 0) {
    throw InputError(in_file(path_, std::string("cannot create output: ") + std::strerror(errno)));
  }
  fchmod(fd, 0644);
  temp_path_ = pattern;
  file_ = fdopen(fd, "wb");
  if (file_ == nullptr) {
    const int error = errno;
    ::close(fd);
    std::remove(temp_path_.c_str());
    throw InputError(in_file(path_, std::string("cannot create output: ") + std::strerror(error)));
  }
}

OutputFile::~OutputFile() {
  if (to_stdout_ || file_ == nullptr) return;
  std::fclose(file_);
  std::remove(temp_path_.c_str());
}

void OutputFile::flush_buffer() {
  if (buffer_.empty() || failed_) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) failed_ = true;
  buffer_.clear();
}

void OutputFile::write(std::string_view bytes) {
  buffer_.append(bytes);
  if (buffer_.size() >= kBufferSize) flush_buffer();
}

void OutputFile::commit() {
  flush_buffer();
  if (std::fflush(file_) != 0) failed_ = true;
  const int error = errno;
  if (to_stdout_) {
    if (failed_) throw InputError(in_file("<stdout>", std::string("write failed: ") + std::strerror(error)));
    return;
  }
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  if (failed_) {
    std::remove(temp_path_.c_str());
    throw InputError(in_file(path_, std::string("write failed: ") + std::strerror(error)));
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int rename_error = errno;
    std::remove(temp_path_.c_str());
    throw InputError(in_file(path_, std::string("cannot move output into place: ") +
                                        std::strerror(rename_error)));
  }
}

bool same_file(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return false;
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace posec
