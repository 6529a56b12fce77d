// Whole-file input from a path or standard input.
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
