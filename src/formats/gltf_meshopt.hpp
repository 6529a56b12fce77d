// EXT_meshopt_compression for the glTF writer (--compress meshopt): every buffer view encoded by
// meshoptimizer's vertex codec in ATTRIBUTES mode, which gives back the very bytes; the views then
// point into a fallback buffer that holds no data, their extension into the compressed one. Views
// of a reduced animation's outputs may hold their values encoded for a filter (QUATERNION for
// rotations, EXPONENTIAL for translations and scales): lossy, so the reduction chooses and
// verifies its keys on what the filters decode (quaternion_filter, exponential_filter).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/gltf_write_document.hpp"

namespace posec::gltf_write {

struct CompressedBuffer {
  std::vector<std::string> pieces;  // the compressed bytes of each view
  BinaryLayout layout;              // over `pieces`, buffer 0
};

// Encodes each of data's views (its element size from the accessor over it) into `out` and
// rewrites data.views to name them; buffer 1 becomes the fallback.
void compress_views(BinaryData& data, CompressedBuffer& out);

// `count` rotations through the QUATERNION filter at `bits` (4 to 16) per component: the four
// shorts stored of each, and the rotation a player decodes from them (normalised shorts, as floats).
void quaternion_filter(const float* q, std::size_t count, int bits, std::int16_t* encoded, float* decoded);

// `count` vectors of `width` (1 to 4) floats through the EXPONENTIAL filter, each rounded to a
// multiple of the largest power of two at most `quantum`, one exponent a vector (so that the
// mantissas of a smooth track change little from key to key): the words stored, the floats decoded.
void exponential_filter(const float* v, std::size_t count, int width, double quantum, std::uint32_t* encoded,
                        float* decoded);

// The document's buffers for a compressed file: the compressed one, and the fallback of
// `uncompressed` bytes that holds no data; the extension listed as used and required.
[[nodiscard]] ordered_json meshopt_buffers(ordered_json& doc, const CompressedBuffer& compressed, std::size_t uncompressed);

}  // namespace posec::gltf_write
