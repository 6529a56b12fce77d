// libFuzzer target: posec::read_gltf on the bytes as a GLB ("fuzz.glb") and, when they start with
// '{', as a .gltf ("fuzz.gltf").
//
// No file-system access. read_gltf lets tinygltf load a buffer's (or image's) external URI from beside
// the file with tinygltf's default file-system callbacks, and tinygltf 2.7 puts no bound on the URI:
// "../../../../etc/shadow", "/proc/self/fd/0" (JoinPath(".", "/x") is ".//x", but ".." climbs), a FIFO
// (fopen blocks: a hang), /proc/kcore or any large file (memory), a device. So this target defines the
// callbacks' default functions itself: tinygltf::TinyGLTF's constructor is inline in tiny_gltf.h and
// takes their addresses (&tinygltf::FileExists, …) inside posec's own gltf_reader.cpp, and a
// definition in the executable takes precedence over libtinygltf.so's, so every lookup of an external
// file made while fuzzing sees "no such file" and reads nothing. LLVMFuzzerInitialize checks that this
// interposition is in force, and aborts if it is not (e.g. a tinygltf built into posec statically).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "posec/gltf.hpp"

namespace {
std::size_t g_external_lookups = 0;
}  // namespace

namespace tinygltf {

bool FileExists(const std::string& /*abs_filename*/, void* /*user_data*/) {
  ++g_external_lookups;
  return false;
}

std::string ExpandFilePath(const std::string& filepath, void* /*user_data*/) { return filepath; }

bool ReadWholeFile(std::vector<unsigned char>* /*out*/, std::string* err, const std::string& filepath,
                   void* /*user_data*/) {
  ++g_external_lookups;
  if (err != nullptr) *err += "fuzzing reads no file: " + filepath + "\n";
  return false;
}

bool WriteWholeFile(std::string* err, const std::string& filepath,
                    const std::vector<unsigned char>& /*contents*/, void* /*user_data*/) {
  if (err != nullptr) *err += "fuzzing writes no file: " + filepath + "\n";
  return false;
}

}  // namespace tinygltf

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A .gltf whose only buffer is external and really exists (this very executable's directory
  // always holds "."): with tinygltf's own callbacks it would be found; here it must not be.
  static const char probe[] =
      R"({"asset":{"version":"2.0"},"buffers":[{"uri":"fuzz_gltf_probe_that_must_not_be_read.bin","byteLength":4}]})";
  try {
    (void)posec::read_gltf(probe, "fuzz.gltf", {}, {});
  } catch (const posec::InputError&) {
  }
  if (g_external_lookups == 0) {
    std::fprintf(stderr,
                 "posec fuzz: tinygltf's file-system callbacks are not the ones of fuzz_gltf.cpp; refusing "
                 "to fuzz a reader that can open any file a glTF names\n");
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = posec_fuzz::as_text(data, size);
  posec_fuzz::WarningCounter counter;
  const posec::GltfReadOptions options;
  posec_fuzz::expect_success_or_input_error([&] {
    const posec::GltfDocument document = posec::read_gltf(bytes, "fuzz.glb", options, counter.warnings());
    posec_fuzz::check_skeleton(document.skeleton);
    posec_fuzz::check_clip(document.skeleton, document.clip);
  });
  if (!bytes.empty() && bytes.front() == '{') {
    posec_fuzz::expect_success_or_input_error([&] {
      const posec::GltfDocument document = posec::read_gltf(bytes, "fuzz.gltf", options, counter.warnings());
      posec_fuzz::check_skeleton(document.skeleton);
      posec_fuzz::check_clip(document.skeleton, document.clip);
    });
  }
  return 0;
}
