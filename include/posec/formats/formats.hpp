// The kinds of file posec knows (see format_table.hpp for the table itself): what it writes (chosen
// by the output's extension or --to) and what it reads (told by one rule for every command from the
// file's first bytes).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace posec {

enum class OutputFormat { WorldCsv, Bvh, SkeletonJson, Glb, Gltf, Png, Svg, Pdf };

[[nodiscard]] std::string_view format_name(OutputFormat format);
[[nodiscard]] std::optional<OutputFormat> parse_output_format(std::string_view name);
// Every format posec writes, in the order --help lists them (the format table's).
[[nodiscard]] std::vector<std::string_view> output_format_names();
// "csv, bvh, json, glb, gltf, png, svg and pdf", for messages.
[[nodiscard]] std::string output_format_list();

// The output format for a path and --to (empty: not given): --to, or else the extension. A --to
// that contradicts the path's known extension is refused, as is a path that says no format.
[[nodiscard]] OutputFormat resolve_output_format(const std::string& path, const std::string& explicit_format);

// What a file is, as its first bytes tell.
// Pictures are written only; read, they are named for what they are.
enum class FileKind { Bvh, Glb, GltfJson, SkeletonJson, PoseJson, PoseCsv, WorldCsv, Png, Svg, Pdf, Unknown };

// "a BVH file", "a posec pose file (JSON)", … for messages that say what a file is.
[[nodiscard]] std::string_view describe(FileKind kind);

// One rule for every command, from the first bytes of the file (`head`, after a UTF-8 byte order
// mark and blanks): the GLB magic; JSON whose top level has "asset" (glTF) or "format"
// ("posec-skeleton", "posec-pose"); HIERARCHY (BVH); a CSV whose header starts
// "frame,time,joint," (world CSV); the PNG signature, "%PDF", "<svg" or "<?xml" (pictures). Only when the bytes do not say (an empty file, JSON that names
// none of these, bytes of no known format) does the extension decide; text with no known
// extension is a pose CSV.
[[nodiscard]] FileKind sniff_file(std::string_view path, std::string_view head);

// The path's extension in lower case, without the dot ("" for none).
[[nodiscard]] std::string lower_extension(std::string_view path);

}  // namespace posec
