// What the glTF reader does before tinygltf sees a byte: the GLB container checked (faults at their
// byte offset), the JSON parsed (syntax errors at LINE:COL) and checked (every fault at its JSON
// pointer), and external buffer files read safely, so that tinygltf, whose file-system callbacks
// posec replaces, reads no file itself and finds nothing to reject in what posec reads.
#pragma once

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
class TinyGLTF;
}

namespace posec::gltf_input {

struct Prepared {
  bool binary = false;
  std::string_view json;  // the JSON text: the whole .gltf, or the GLB's JSON chunk
  std::string base_dir;   // the input's folder as tinygltf is given it ("." for a bare name)
  // Per animation, the JSON index of each channel tinygltf keeps (it drops those without a
  // target node, which glTF allows), in order: model channel k is JSON channel channels[a][k].
  std::vector<std::vector<std::size_t>> channels;
  // External buffer files, already read (byteLength bytes each), under the path tinygltf asks for;
  // a queue per path, since two buffers may name one file.
  std::map<std::string, std::deque<std::vector<unsigned char>>> files;
  // Paths tinygltf will ask for as external images: posec reads no image, so these get one byte
  // that the no-op image loader ignores.
  std::set<std::string> images;
  std::vector<std::string> external_files;  // the buffer files read, as <folder>/<name>
};

// Checks and reads as above. Throws InputError.
[[nodiscard]] Prepared prepare(std::string_view bytes, const std::string& path);

// Installs file-system callbacks that serve `prepared.files` and `prepared.images` and nothing
// else: no disk access, no writes. `prepared` must outlive the load.
void install_callbacks(tinygltf::TinyGLTF& loader, Prepared& prepared);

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
