// Reads pose CSV: a header of DoF names (optionally led by `time` or `frame`), one row per frame.
#include <cmath>

#include <fast_float/fast_float.h>

#include "core/suggest.hpp"
#include "io/pose_finish.hpp"
#include "io/shown_text.hpp"
#include "posec/number_format.hpp"
#include "posec/pose_reader.hpp"

namespace posec {

namespace {

struct Field {
  std::string_view text;  // unquoted
  std::string unescaped;  // for quoted fields with doubled quotes
  std::size_t column = 1;
  bool quoted = false;
  [[nodiscard]] std::string_view value() const { return quoted ? std::string_view(unescaped) : text; }
};

struct Line {
  std::string_view text;
  std::size_t number = 0;
};

// Splits the text into lines (LF or CRLF), keeping line numbers.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(Line& line) {
    if (pos_ >= text_.size()) return false;
    const auto end = text_.find('\n', pos_);
    std::string_view raw = text_.substr(pos_, end == std::string_view::npos ? std::string_view::npos
                                                                            : end - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    line = {raw, ++number_};
    return true;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

bool is_blank(std::string_view s) {
  for (char c : s) {
    if (c != ' ' && c != '\t') return false;
  }
  return true;
}

std::string_view trim(std::string_view s, std::size_t& column) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
    ++column;
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// RFC 4180 fields of one line. Quoted fields may hold commas and doubled quotes (not line breaks).
std::vector<Field> split(const Line& line, const std::string& source) {
  std::vector<Field> fields;
  const std::string_view s = line.text;
  std::size_t i = 0;
  while (true) {
    Field field;
    field.column = i + 1;
    std::size_t start = i;
    while (start < s.size() && (s[start] == ' ' || s[start] == '\t')) ++start;
    if (start < s.size() && s[start] == '"') {
      field.quoted = true;
      field.column = start + 1;
      std::size_t j = start + 1;
      while (true) {
        if (j >= s.size()) {
          throw InputError(at_position(source, line.number, start + 1, "unterminated quoted field"));
        }
        if (s[j] == '"') {
          if (j + 1 < s.size() && s[j + 1] == '"') {
            field.unescaped += '"';
            j += 2;
            continue;
          }
          ++j;
          break;
        }
        field.unescaped += s[j++];
      }
      while (j < s.size() && (s[j] == ' ' || s[j] == '\t')) ++j;
      if (j < s.size() && s[j] != ',') {
        throw InputError(at_position(source, line.number, j + 1,
                                     "unexpected character after a quoted field"));
      }
      i = j;
    } else {
      const auto comma = s.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? s.size() : comma;
      std::size_t column = i + 1;
      field.text = trim(s.substr(i, end - i), column);
      field.column = column;
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= s.size()) break;
    ++i;  // the comma
  }
  return fields;
}

enum class IndexColumn { None, Time, Frame };

struct ParsedCsv {
  IndexColumn index = IndexColumn::None;
  std::vector<std::int64_t> columns;  // Φ index per data column (−1 without a skeleton)
  std::vector<double> index_values;
  std::vector<std::size_t> row_lines;
  std::size_t header_line = 0;
};

double parse_number(const Field& field, const Line& line, const std::string& source) {
  const std::string_view text = field.value();
  // fast_float reads JSON-like numbers; spreadsheets also write an explicit plus sign.
  const std::string_view digits =
      text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+' ? text.substr(1) : text;
  double value = 0.0;
  const auto result = fast_float::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (result.ec != std::errc() || result.ptr != digits.data() + digits.size()) {
    if (result.ec == std::errc::result_out_of_range) {
      throw InputError(at_position(source, line.number, field.column,
                                   "number \"" + shown(text) + "\" is out of range of a double"));
    }
    throw InputError(at_position(source, line.number, field.column,
                                 "expected a number, got \"" + shown(text) + "\""));
  }
  if (!std::isfinite(value)) {
    const bool spelled = text.find_first_of("nNiI") != std::string_view::npos;
    throw InputError(at_position(source, line.number, field.column,
                                 "\"" + shown(text) + "\" " +
                                     (spelled ? "is not a finite number"
                                              : "is out of range of a double")));
  }
  return value;
}

// Reads header and rows. `rest` (file units) fills empty cells; without a skeleton only the shape
// and the numbers are checked.
ParsedCsv parse(std::string_view text, const std::string& source, const Skeleton* skeleton,
                const std::vector<double>& rest, Clip& clip) {
  ParsedCsv parsed;
  LineReader reader(text);
  Line line;
  bool have_header = false;
  while (reader.next(line)) {
    if (is_blank(line.text)) continue;
    have_header = true;
    break;
  }
  if (!have_header) throw InputError(in_file(source, "empty pose file: expected a header of DoF names"));
  parsed.header_line = line.number;
  const std::vector<Field> header = split(line, source);
  std::size_t first = 0;
  if (header[0].value() == "time" || header[0].value() == "frame") {
    parsed.index = header[0].value() == "time" ? IndexColumn::Time : IndexColumn::Frame;
    first = 1;
  }
  std::vector<std::string> names;
  if (skeleton != nullptr) {
    for (const Dof& dof : skeleton->dofs) names.push_back(dof.full_name);
  }
  std::vector<bool> used(skeleton ? skeleton->dofs.size() : 0, false);
  for (std::size_t c = first; c < header.size(); ++c) {
    const std::string name(header[c].value());
    if (name.empty()) {
      throw InputError(at_position(source, line.number, header[c].column, "empty column name"));
    }
    if (skeleton == nullptr) {
      parsed.columns.push_back(-1);
      continue;
    }
    const auto index = skeleton->find_dof(name);
    if (!index) {
      std::string hint = suggestion_suffix(name, names);
      if (c == 0 && hint.empty() && (name == "Time" || name == "Frame" || name == "t")) {
        hint = " (a leading index column is named \"time\" or \"frame\")";
      }
      throw InputError(at_position(source, line.number, header[c].column,
                                   "unknown DoF \"" + shown(name) + "\"" + hint));
    }
    if (used[*index]) {
      throw InputError(at_position(source, line.number, header[c].column,
                                   "DoF \"" + shown(name) + "\" is listed twice"));
    }
    used[*index] = true;
    parsed.columns.push_back(static_cast<std::int64_t>(*index));
  }
  clip.dof_count = rest.size();
  while (reader.next(line)) {
    if (is_blank(line.text)) continue;
    const std::vector<Field> fields = split(line, source);
    if (fields.size() != header.size()) {
      throw InputError(at_position(source, line.number, 1,
                                   "expected " + std::to_string(header.size()) +
                                       " fields as in the header, got " +
                                       std::to_string(fields.size())));
    }
    const std::span<double> frame = clip.append_frame(rest);
    if (parsed.index != IndexColumn::None) {
      if (fields[0].value().empty()) {
        throw InputError(at_position(source, line.number, fields[0].column,
                                     std::string("missing ") +
                                         (parsed.index == IndexColumn::Time ? "time" : "frame")));
      }
      parsed.index_values.push_back(parse_number(fields[0], line, source));
    }
    for (std::size_t c = first; c < fields.size(); ++c) {
      if (fields[c].value().empty()) continue;  // the DoF's rest value
      const double value = parse_number(fields[c], line, source);
      const std::int64_t dof = parsed.columns[c - first];
      if (dof >= 0) frame[static_cast<std::size_t>(dof)] = value;
    }
    parsed.row_lines.push_back(line.number);
  }
  if (parsed.row_lines.empty()) {
    throw InputError(at_position(source, parsed.header_line, 1, "no frames after the header"));
  }
  return parsed;
}

// Checks the index column and derives the frame rate from times.
double check_index(const ParsedCsv& parsed, const std::string& source, double fps) {
  const auto& v = parsed.index_values;
  if (parsed.index == IndexColumn::Frame) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const bool integer = v[i] == std::floor(v[i]);
      if (!integer || (i > 0 && v[i] != v[i - 1] + 1)) {
        throw InputError(at_position(source, parsed.row_lines[i], 1,
                                     "frame " + format_number(v[i]) + (integer ? " does not follow frame " + format_number(i > 0 ? v[i - 1] : 0) + "; frames must be consecutive" : " is not a whole number")));
      }
    }
  } else if (parsed.index == IndexColumn::Time && v.size() > 1) {
    const double spacing = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
    if (!(spacing > 0.0)) {
      throw InputError(at_position(source, parsed.row_lines[1], 1,
                                   "times must increase from row to row"));
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double expected = v.front() + spacing * static_cast<double>(i);
      if (std::abs(v[i] - expected) > 1e-4 * spacing) {
        throw InputError(at_position(source, parsed.row_lines[i], 1,
                                     "time " + format_number(v[i]) + " is off the even spacing of " +
                                         format_number(spacing) +
                                         " s; frames must be evenly spaced"));
      }
    }
    fps = 1.0 / spacing;
    if (!(fps >= 1e-6 && fps <= 1e6)) {
      throw InputError(at_position(source, parsed.row_lines[1], 1,
                                   "times " + format_number(spacing) + " s apart make a frame rate outside 1e-6 to 1e6"));
    }
    if (fps >= 0.5 && std::abs(fps - std::round(fps)) <= 1e-4) fps = std::round(fps);  // never to 0
  }
  return fps;
}

}  // namespace

Clip read_pose_csv(std::string_view text, const std::string& source, const Skeleton& skeleton,
                   const PoseReadOptions& options, const Warnings& warnings) {
  const double angle_factor = radians_per(skeleton.angle_unit);
  std::vector<double> rest = skeleton.rest_pose();
  for (std::size_t d = 0; d < rest.size(); ++d) {
    if (skeleton.dofs[d].kind == DofKind::Angle) rest[d] /= angle_factor;
  }
  Clip clip;
  const ParsedCsv parsed = parse(text, source, &skeleton, rest, clip);
  clip.fps = check_index(parsed, source, options.default_fps);
  clip.frame_lines = parsed.row_lines;
  if (options.fps_override) clip.fps = *options.fps_override;
  finish_clip(skeleton, clip, angle_factor,
              [&](std::size_t frame, std::string message) {
                return at_position(source, parsed.row_lines[frame], 1, std::move(message));
              },
              source, warnings);
  return clip;
}

void check_pose_csv_structure(std::string_view text, const std::string& source) {
  Clip clip;
  const ParsedCsv parsed = parse(text, source, nullptr, {}, clip);
  (void)check_index(parsed, source, 30.0);
}

}  // namespace posec
