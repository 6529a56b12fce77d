// Input from a path or standard input, whole or in pieces.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>

#include <cerrno>
#include <cstring>

#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"

namespace posec {

InputStream::InputStream(std::string path) : path_(std::move(path)) {
  const bool from_stdin = path_ == "-";
  display_name_ = from_stdin ? "<stdin>" : path_;
  file_ = from_stdin ? stdin : std::fopen(path_.c_str(), "rb");
  if (file_ == nullptr) {
    throw InputError(in_file(path_, std::string("cannot open: ") + std::strerror(errno)));
  }
  owned_ = !from_stdin;
  struct stat info {};
  if (owned_ && ::fstat(fileno(file_), &info) == 0 && S_ISREG(info.st_mode)) {
    size_ = static_cast<std::uint64_t>(info.st_size);
  }
}

std::string InputStream::tail(std::size_t bytes) const {
  if (!size_) return {};
  const std::uint64_t count = std::min<std::uint64_t>(bytes, *size_);
  std::string text(static_cast<std::size_t>(count), '\0');
  // pread leaves the stream's position alone.
  const ssize_t got = ::pread(fileno(file_), text.data(), text.size(), static_cast<off_t>(*size_ - count));
  if (got < 0) return {};
  text.resize(static_cast<std::size_t>(got));
  return text;
}

InputStream::~InputStream() {
  if (owned_) std::fclose(file_);
}

bool InputStream::read_more(std::string& buffer, std::size_t max) {
  if (ended_ || max == 0) return !ended_;
  const std::size_t before = buffer.size();
  buffer.resize(before + max);
  const std::size_t got = std::fread(buffer.data() + before, 1, max, file_);
  buffer.resize(before + got);
  if (got == 0) {
    if (std::ferror(file_) != 0) {
      throw InputError(in_file(display_name_, std::string("cannot read: ") + std::strerror(errno)));
    }
    ended_ = true;
    return false;
  }
  return true;
}

void InputStream::read_rest(std::string& buffer) {
  // A regular file is read in one piece of its size, so a large file costs its size once, not the
  // doubling of a growing string.
  if (size_ && *size_ > buffer.size()) buffer.reserve(static_cast<std::size_t>(*size_) + 1);
  while (read_more(buffer, std::max<std::size_t>(1 << 16, buffer.capacity() - buffer.size()))) {
  }
}

TextInput read_input(const std::string& path) {
  InputStream stream(path);
  TextInput input{stream.path(), stream.display_name(), {}};
  stream.read_rest(input.text);
  return input;
}

}  // namespace posec
