// libFuzzer target: posec::read_gltf on the bytes as a GLB ("fuzz.glb") and, when they start with
// '{', as a .gltf ("fuzz.gltf").
//
// No file-system access. read_gltf reads external buffer files through one replaceable function
// (src/formats/gltf_input.hpp) and nothing else touches the disk (images are never read). This target replaces that function with one that reads nothing and counts
// the lookups; LLVMFuzzerInitialize checks that a .gltf naming a real file beside it reaches the
// replacement, and aborts if not, rather than fuzz a reader that can open files.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "posec/formats/gltf.hpp"

// From src/formats/gltf_input.hpp (declared here so that the target also builds against the plain
// posec::posec, whose interface does not include src/).
namespace posec::gltf_input {
using BufferFileReader = std::optional<std::string> (*)(const std::string& folder, const std::string& name,
                                                        std::size_t length, std::vector<unsigned char>& out);
void set_buffer_file_reader(BufferFileReader reader);
}  // namespace posec::gltf_input

namespace {
std::size_t g_external_lookups = 0;

std::optional<std::string> read_nothing(const std::string& /*folder*/, const std::string& name, std::size_t /*length*/,
                                        std::vector<unsigned char>& /*out*/) {
  ++g_external_lookups;
  return "fuzzing reads no file: " + name;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  posec::gltf_input::set_buffer_file_reader(&read_nothing);
  // A .gltf whose only buffer is external, holds the keys of its animation (so that it is read)
  // and names a file: with the default reader it would be opened; here it must not be.
  static const char probe[] =
      R"({"asset":{"version":"2.0"},"nodes":[{"name":"a"}],
          "animations":[{"samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}]}],
          "accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"SCALAR"},
                       {"bufferView":1,"componentType":5126,"count":1,"type":"VEC3"}],
          "bufferViews":[{"buffer":0,"byteLength":4},{"buffer":0,"byteOffset":4,"byteLength":12}],
          "buffers":[{"uri":"fuzz_gltf_probe_that_must_not_be_read.bin","byteLength":16}]})";
  try {
    (void)posec::read_gltf(probe, "fuzz.gltf", {}, {});
  } catch (const posec::InputError&) {
  }
  if (g_external_lookups == 0) {
    std::fprintf(stderr,
                 "posec fuzz: the glTF reader did not read external buffers through the replaced reader; refusing "
                 "to fuzz a reader that can open any file a glTF names\n");
    std::abort();
  }
  return 0;
}

namespace {

// A skinned mesh the reader gives: every index in range, every vertex's weights summing to 1.
void check_mesh(const std::optional<posec::SkinnedMesh>& mesh) {
  if (!mesh) return;
  const std::size_t vertices = mesh->vertex_count();
  bool ok = mesh->positions.size() == 3 * vertices && mesh->joints.size() == mesh->influences * vertices &&
            mesh->weights.size() == mesh->joints.size() && mesh->inverse_bind.size() == mesh->joint_names.size() &&
            mesh->triangles.size() % 3 == 0;
  for (const std::uint32_t v : mesh->triangles) ok = ok && v < vertices;
  for (const std::uint32_t j : mesh->joints) ok = ok && j < mesh->joint_names.size();
  for (std::size_t v = 0; ok && v < vertices; ++v) {
    double sum = 0.0;
    for (std::size_t i = 0; i < mesh->influences; ++i) sum += mesh->weights[v * mesh->influences + i];
    // A vertex without weight is kept (its triangles are not): all 0.
    ok = std::abs(sum - 1.0) < 1e-5 || sum == 0.0;
  }
  if (!ok) {
    std::fprintf(stderr, "fuzz_gltf: a skinned mesh with an index out of range or weights not summing to 1\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = posec_fuzz::as_text(data, size);
  posec_fuzz::WarningCounter counter;
  posec::GltfReadOptions options;
  options.read_mesh = true;
  posec_fuzz::expect_success_or_input_error([&] {
    const posec::GltfDocument document = posec::read_gltf(bytes, "fuzz.glb", options, counter.warnings());
    posec_fuzz::check_skeleton(document.skeleton);
    posec_fuzz::check_clip(document.skeleton, document.clip);
    check_mesh(document.mesh);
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
