// The format table and the one sniffing rule.
#include "posec/formats/formats.hpp"

#include <vector>

#include "formats/json_pull.hpp"
#include "formats/text_window.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/format_table.hpp"

namespace posec {

namespace {

std::string_view skip_bom_and_blanks(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == '\r' || text.front() == '\n')) {
    text.remove_prefix(1);
  }
  return text;
}

// A JSON document's kind by its top-level keys, as far as the head holds them: "asset" makes it
// glTF, "format" a posec file. Unknown when neither shows before the head ends or breaks.
FileKind sniff_json(std::string_view head) {
  const std::string text(head);
  TextWindow window(text);
  json::PullParser parser(window, "");
  try {
    if (parser.next() != json::Token::BeginObject) return FileKind::Unknown;
    for (json::Token token = parser.next(); token != json::Token::End; token = parser.next()) {
      if (token != json::Token::Key || parser.depth() != 1) continue;
      if (parser.text() == "asset") return FileKind::GltfJson;
      if (parser.text() == "format") {
        if (parser.next() != json::Token::String) return FileKind::Unknown;
        if (parser.text() == "posec-skeleton") return FileKind::SkeletonJson;
        if (parser.text() == "posec-pose") return FileKind::PoseJson;
        return FileKind::Unknown;
      }
    }
  } catch (const InputError&) {
    // Broken JSON, or a head that ends inside the document: what has been seen did not say.
  }
  return FileKind::Unknown;
}

// The kind the path's extension names, the longest of the table's that matches.
FileKind by_extension(std::string_view path) {
  const std::string lower = [&] {
    std::string text(path);
    for (char& c : text) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
    return text;
  }();
  FileKind best = FileKind::Unknown;
  std::size_t best_length = 0;
  for (const FormatEntry& entry : format_table()) {
    for (const std::string_view ext : entry.read_extensions) {
      if (ext.size() > best_length && lower.size() > ext.size() && lower.ends_with(ext) &&
          lower[lower.size() - ext.size() - 1] == '.') {
        best = entry.kind;
        best_length = ext.size();
      }
    }
  }
  return best;
}

// The output formats, in the table's order.
std::vector<const FormatEntry*> outputs() {
  std::vector<const FormatEntry*> list;
  for (const FormatEntry& entry : format_table()) {
    if (entry.output) list.push_back(&entry);
  }
  return list;
}

}  // namespace

std::string_view format_name(OutputFormat format) { return format_entry(format).name; }

std::optional<OutputFormat> parse_output_format(std::string_view name) {
  for (const FormatEntry* entry : outputs()) {
    if (entry->name == name) return entry->output;
  }
  return std::nullopt;
}

std::vector<std::string_view> output_format_names() {
  std::vector<std::string_view> names;
  for (const FormatEntry* entry : outputs()) names.push_back(entry->name);
  return names;
}

namespace {
// The formats' names, each after `prefix`, the last after `conjunction`: "csv, bvh … and gltf".
std::string listed(const char* prefix, const char* conjunction) {
  const std::vector<const FormatEntry*> list_of = outputs();
  std::string list;
  for (std::size_t i = 0; i < list_of.size(); ++i) {
    if (i > 0) list += i + 1 == list_of.size() ? conjunction : ", ";
    list += prefix;
    list += list_of[i]->name;
  }
  return list;
}
}  // namespace

std::string output_format_list() { return listed("", " and "); }

std::string lower_extension(std::string_view path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash)) return "";
  std::string ext(path.substr(dot + 1));
  for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
  return ext;
}

OutputFormat resolve_output_format(const std::string& path, const std::string& explicit_format) {
  const std::string ext = lower_extension(path);
  const std::optional<OutputFormat> by_name = parse_output_format(ext);
  if (!explicit_format.empty()) {
    const std::optional<OutputFormat> chosen = parse_output_format(explicit_format);
    if (!chosen) {
      throw InputError(in_options("unknown output format \"" + explicit_format + "\"; this posec writes " +
                                  output_format_list()));
    }
    if (by_name && *by_name != *chosen) {
      throw InputError(in_file(path, option_ref("output_format") + " " + explicit_format + " contradicts the name's ." + ext +
                                         "; name the file ." + explicit_format + " or drop " + option_ref("output_format")));
    }
    return *chosen;
  }
  if (by_name) return *by_name;
  if (path == "-") throw InputError(in_file("<stdout>", "writing to standard output needs " + option_ref("output_format") + " FORMAT (" + output_format_list() + ")"));
  if (ext.empty()) {
    throw InputError(in_file(path, "cannot tell the output format from the file name; use a " + listed(".", " or ") +
                                   " extension, or " + option_ref("output_format")));
  }
  throw InputError(in_file(path, "unknown output format \"" + ext + "\"; this posec writes " + output_format_list()));
}

std::string_view describe(FileKind kind) { return format_entry(kind).what; }

FileKind sniff_file(std::string_view path, std::string_view head) {
  if (head.starts_with("glTF")) return FileKind::Glb;
  if (head.starts_with("\x89PNG\r\n\x1a\n")) return FileKind::Png;
  if (head.starts_with("%PDF")) return FileKind::Pdf;
  const std::string_view text = skip_bom_and_blanks(head);
  if (text.empty()) return by_extension(path);
  if (text.starts_with("HIERARCHY")) return FileKind::Bvh;
  if (text.front() == '{') {
    const FileKind kind = sniff_json(text);
    if (kind != FileKind::Unknown) return kind;
    const FileKind named = by_extension(path);
    return named == FileKind::GltfJson || named == FileKind::PoseJson ? named : FileKind::SkeletonJson;
  }
  if (text.starts_with("frame,time,joint,")) return FileKind::WorldCsv;
  if (text.starts_with("<svg") || text.starts_with("<?xml")) return FileKind::Svg;
  // Bytes that are none of these: what the name says, whose reader then says what is wrong with
  // them; else a pose CSV.
  const FileKind named = by_extension(path);
  return named == FileKind::Unknown ? FileKind::PoseCsv : named;
}

}  // namespace posec
