// Whole-file input from a path or standard input.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "posec/error.hpp"
#include "posec/input.hpp"

namespace posec {

TextInput read_input(const std::string& path) {
  TextInput input;
  input.path = path;
  const bool from_stdin = path == "-";
  input.display_name = from_stdin ? "<stdin>" : path;
  std::FILE* file = from_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw InputError(in_file(path, std::string("cannot open: ") + std::strerror(errno)));
  }
  // A regular file is read in one piece into a buffer of its size, so a large clip costs its size
  // once, not the doubling of a growing string.
  struct stat info {};
  if (!from_stdin && ::fstat(fileno(file), &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0) {
    input.text.resize(static_cast<std::size_t>(info.st_size));
    const std::size_t got = std::fread(input.text.data(), 1, input.text.size(), file);
    input.text.resize(got);
  }
  char chunk[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, file)) > 0) input.text.append(chunk, n);
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  if (!from_stdin) std::fclose(file);
  if (failed) {
    throw InputError(in_file(input.display_name, std::string("cannot read: ") + std::strerror(error)));
  }
  return input;
}

}  // namespace posec
