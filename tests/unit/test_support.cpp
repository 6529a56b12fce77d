#include "unit/test_support.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace posec::test {

std::filesystem::path source_dir() { return POSEC_SOURCE_DIR; }

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace posec::test
