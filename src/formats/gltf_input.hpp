// The glTF reader's input: the GLB container checked (faults at their byte offset), the JSON parsed
// once (syntax errors at LINE:COL) and checked (every fault at its JSON pointer), external buffer
// files read safely, and what posec reads of it all returned as a Model.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/gltf_model.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

// Checks and reads as above. The model may borrow from `bytes` (a GLB's BIN chunk), which must
// outlive it. Faults in parts posec does not use (gltf_used_parts.hpp) are one warning, and those
// parts are left empty in the model; meshes are used only with `read_meshes`. Throws InputError,
// first of all for a file without nodes.
[[nodiscard]] Model load(std::string_view bytes, const std::string& path, bool read_meshes, const Warnings& warnings);

// Reads `length` bytes of the external buffer file `name` (a relative path, %-decoded, that does
// not climb out lexically) in `folder`. Returns why not, or nothing when `out` holds the bytes.
using BufferFileReader = std::optional<std::string> (*)(const std::string& folder, const std::string& name,
                                                        std::size_t length, std::vector<unsigned char>& out);

// The default reader: only a regular file that resolves (after `..` and symlinks) to a path inside
// `folder`; FIFOs, devices and directories are refused without blocking (opened O_NONBLOCK and
// checked with fstat); a file shorter than `length` is refused; no more than `length` is read.
std::optional<std::string> read_buffer_file(const std::string& folder, const std::string& name, std::size_t length,
                                            std::vector<unsigned char>& out);

// Replaces the reader (nullptr: the default). tests/fuzz/fuzz_gltf.cpp installs one that reads
// nothing, so that fuzzing never touches the disk.
void set_buffer_file_reader(BufferFileReader reader);
[[nodiscard]] BufferFileReader buffer_file_reader();  // the one in force

}  // namespace posec::gltf_input
