// Input from a path or standard input, whole or in pieces. Reads go straight to the descriptor, in
// the sizes the readers ask for: no stdio buffer between the file and the text, and a regular file
// is read with sequential read-ahead advised.
#include <fcntl.h>
#include <poll.h>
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
  fd_ = from_stdin ? STDIN_FILENO : ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(in_file(path_, std::string("cannot open: ") + std::strerror(errno)));
  }
  owned_ = !from_stdin;
  struct stat info {};
  if (owned_ && ::fstat(fd_, &info) == 0 && S_ISREG(info.st_mode)) {
    size_ = static_cast<std::uint64_t>(info.st_size);
    // Only advice: the kernel reads further ahead, which a reader going front to back wants.
    (void)::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
  }
}

std::string InputStream::tail(std::size_t bytes) const {
  if (!size_) return {};
  const std::uint64_t count = std::min<std::uint64_t>(bytes, *size_);
  std::string text(static_cast<std::size_t>(count), '\0');
  // pread leaves the stream's position alone.
  const ssize_t got = ::pread(fd_, text.data(), text.size(), static_cast<off_t>(*size_ - count));
  if (got < 0) return {};
  text.resize(static_cast<std::size_t>(got));
  return text;
}

InputStream::~InputStream() {
  if (owned_) ::close(fd_);
}

std::size_t InputStream::read_into(char* out, std::size_t max) { return read_some(out, max, false); }

std::size_t InputStream::read_arrived(char* out, std::size_t max) { return read_some(out, max, !size_); }

std::size_t InputStream::read_some(char* out, std::size_t max, bool only_arrived) {
  std::size_t got = 0;
  // Until max or the end, from a pipe as from a file, as fread reads; or, only_arrived, until
  // nothing more is there now.
  while (!ended_ && got < max) {
    if (only_arrived && got > 0) {
      pollfd ready{fd_, POLLIN, 0};
      if (::poll(&ready, 1, 0) <= 0 || (ready.revents & (POLLIN | POLLHUP)) == 0) break;
    }
    const ssize_t n = ::read(fd_, out + got, max - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(in_file(display_name_, std::string("cannot read: ") + std::strerror(errno)));
    }
    if (n == 0) {
      ended_ = true;
      break;
    }
    got += static_cast<std::size_t>(n);
  }
  return got;
}

bool InputStream::read_more(std::string& buffer, std::size_t max) {
  if (ended_ || max == 0) return !ended_;
  const std::size_t before = buffer.size();
  buffer.resize(before + max);
  const std::size_t got = read_into(buffer.data() + before, max);
  buffer.resize(before + got);
  return got > 0;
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
