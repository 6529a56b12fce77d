// Reading an input file (or standard input, named "-") whole.
#pragma once

#include <string>

namespace posec {

struct TextInput {
  std::string path;          // as given; "-" for standard input
  std::string display_name;  // for messages: the path, or "<stdin>"
  std::string text;
};

// Throws InputError when the file cannot be read.
[[nodiscard]] TextInput read_input(const std::string& path);

}  // namespace posec
