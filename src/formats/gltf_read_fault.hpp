// How the glTF reader reports a fault of the file: in the file, or at the JSON pointer of the value
// at fault.
#pragma once

#include <cstddef>
#include <string>

#include "posec/base/error.hpp"

namespace posec::gltf_read {

[[noreturn]] inline void fail(const std::string& path, const std::string& message) {
  throw InputError(in_file(path, message));
}

[[noreturn]] inline void fail_at(const std::string& path, const std::string& pointer, const std::string& message) {
  throw InputError(at_pointer(path, pointer, message));
}

// The pointer of element `index` of a top-level array: item("nodes", 3) is "/nodes/3".
[[nodiscard]] inline std::string item(const char* array, std::size_t index) {
  return std::string("/") + array + "/" + std::to_string(index);
}

}  // namespace posec::gltf_read
