// The glTF reader's check of a parsed document against glTF 2.0, part by part, in the order its
// faults are listed: every value posec reads, and in the parts it does not read every value that a
// glTF reader must refuse (as tinygltf 2.7, which posec once read through, refused them). Each part
// records its faults in the Checker and reads on; gltf_input::load throws them all at once, but
// for those in parts posec does not use (gltf_used_parts.hpp), which it warns of.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "formats/gltf_checker.hpp"
#include "formats/gltf_glb.hpp"

namespace posec::gltf_input {

// The lengths of the document's arrays (0 when absent or not an array), that indices must be under.
struct Counts {
  std::size_t buffers = 0;
  std::size_t views = 0;
  std::size_t accessors = 0;
  std::size_t nodes = 0;
  std::size_t meshes = 0;
  std::size_t skins = 0;
  std::size_t scenes = 0;
  std::size_t cameras = 0;
};

[[nodiscard]] Counts count_arrays(const Json& doc);

// Where a buffer's bytes are, as its check found them.
struct BufferSource {
  // Fallback: an EXT_meshopt_compression fallback, no bytes of its own; its views are decoded into it.
  enum class Kind { GlbChunk, DataUri, File, Fallback };
  Kind kind = Kind::GlbChunk;
  std::uint64_t length = 0;  // byteLength; 0 when the buffer is not usable (a fault is recorded)
  std::string_view payload;  // DataUri: the base64 text, inside the document
  std::string file;          // File: its name, %-decoded, relative, not climbing out
};

// "asset": a glTF 2.x version.
void check_asset(const Json& doc, Checker& c);

// "buffers": a byteLength each, and bytes for it (the GLB's BIN chunk, a data URI, or a file in
// the glTF's folder). One source per buffer of the counts.
[[nodiscard]] std::vector<BufferSource> check_buffers(const Json& doc, const Counts& counts, bool binary,
                                                      const Glb& glb, Checker& c);

// "bufferViews": each inside its buffer. Returns which views are (`view_ok`).
[[nodiscard]] std::vector<bool> check_buffer_views(const Json& doc, const Counts& counts,
                                                   const std::vector<BufferSource>& buffers, Checker& c);

// "accessors": types, counts, a buffer view or a sparse part. Returns which have a buffer view.
[[nodiscard]] std::vector<bool> check_accessors(const Json& doc, const Counts& counts, Checker& c);

// "meshes" (only their indices' accessors), "nodes", "scenes" and "scene", "skins".
void check_meshes(const Json& doc, const Counts& counts, const std::vector<bool>& accessor_has_view, Checker& c);
void check_nodes(const Json& doc, const Counts& counts, Checker& c);
void check_scenes_and_skins(const Json& doc, const Counts& counts, Checker& c);

// "animations": samplers (accessors, interpolation) and channels (sampler, target).
void check_animations(const Json& doc, const Counts& counts, Checker& c);

// The parts posec does not read: materials, images, textures, samplers, cameras, lights.
void check_unread_parts(const Json& doc, const Counts& counts, const std::vector<bool>& view_ok, Checker& c);

}  // namespace posec::gltf_input
