// glTF 2.0: a baked-animation writer (GLB or .gltf) and a reader of skins and TRS animations.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/model/frame_source.hpp"
#include "posec/base/error.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/model/skin_mesh.hpp"

namespace posec {

enum class GltfMesh { Bones, Boxes, None };
enum class GltfBuffers { External, Embed };
enum class UpAxis { Y, Z };

struct GltfWriteOptions {
  bool binary = true;                       // .glb; false: .gltf JSON
  GltfBuffers buffers = GltfBuffers::External;  // .gltf only: a .bin beside it, or a data URI
  std::optional<std::size_t> bind_frame;    // frame of the first clip used as bind pose (default rest)
  bool keep_constant = false;               // keep channels that never leave the rest value
  bool split = true;                        // false: a joint that is not T·R·S is an error
  GltfMesh mesh = GltfMesh::Bones;
  double scale = 1.0;                       // on top of the unit conversion to metres
  UpAxis up = UpAxis::Y;                    // UpAxis::Z turns a Z-up source into glTF's Y-up
  unsigned threads = 0;
  std::function<void(std::size_t, std::size_t)> progress;  // frames done, frames in all
  // Keyframe reduction: keys removed while every joint, and every point of a shell of
  // `shell_radius` around it, stays within `optimize` metres of the per-frame animation at every
  // frame, as a player interpolates (gltf_reduce_tracks.hpp). Shell default: a tenth of the bind
  // pose's height.
  std::optional<double> optimize;
  std::optional<double> shell_radius;
  // With optimize: rotations stored as normalised shorts (16) or bytes (8), their error spent from
  // the same tolerance and verified the same way; 0: floats. With meshopt, 4 to 16: the bits a
  // component keeps in meshopt's QUATERNION filter (decoded to normalised shorts).
  int rotation_bits = 0;
  // EXT_meshopt_compression of every buffer view (meshoptimizer's vertex codec, lossless: the
  // bytes decoded are the bytes the file would hold without it). With optimize, translations also
  // go through its EXPONENTIAL filter, rounded within a sixteenth of the tolerance, and quantised
  // rotations through its QUATERNION filter; both verified with the rest.
  bool meshopt = false;
  // With optimize: a track stored as floats may take CUBICSPLINE keys (tangents fitted by least
  // squares, verified with the rest) where they take fewer bytes than LINEAR ones.
  bool cubic = false;
};

struct GltfClip {
  const Clip* clip = nullptr;  // the frames; or, when null, `feed` gives them
  std::string name;
  FrameSource* feed = nullptr;
};

// Whether write_gltf can take this skeleton's clips as feeds: every joint is T·R·S by construction,
// so no helper nodes have to be decided from the frames beforehand.
[[nodiscard]] bool gltf_streamable(const Skeleton& skeleton);

// Writes the skeleton and its clips (one animation each) to `path` (and, for an external .gltf,
// `<stem>.bin` beside it). Throws InputError; writes nothing on error. A clip given by a feed is
// read once, in order, and never held whole: the skeleton must then be gltf_streamable, and
// --bind-frame cannot refer to it.
void write_gltf(const std::string& path, const Skeleton& skeleton, std::span<const GltfClip> clips,
                const GltfWriteOptions& options);

struct GltfReadOptions {
  std::string root;                 // a node name: read that node tree instead of the first skin
  std::string animation;            // name or index; default the first
  // The frames are the keyframes when every channel shares the same evenly spaced ones, else the
  // animation resampled at 30 fps. `resample` resamples at its rate instead, from the animation's
  // start (the last frame kept when it falls on the grid, within kOnTheGrid); `sample_times` samples at these times
  // from the start instead (for diff, at the other side's frame times).
  std::optional<FrameRate> resample;
  std::optional<std::vector<double>> sample_times;
  bool read_mesh = false;  // also read the skinned meshes (for pictures)
};

struct GltfDocument {
  Skeleton skeleton;
  Clip clip;
  std::vector<std::string> external_files;  // buffers read from beside the file
  // The skinned meshes bound to the joints read, when GltfReadOptions::read_mesh asks and the file
  // has any.
  std::optional<SkinnedMesh> mesh;
};

// Reads a GLB or .gltf (external buffers are looked up beside `path`).
[[nodiscard]] GltfDocument read_gltf(std::string_view bytes, const std::string& path,
                                     const GltfReadOptions& options, const Warnings& warnings);

}  // namespace posec
