// Reads posec's world-matrix and positions CSV back, for `diff` and golden files.
#include <fast_float/fast_float.h>

#include <cmath>
#include <map>

#include "formats/shown_text.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/world_csv.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

constexpr std::string_view kMatrixHeader =
    "frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,m33";
constexpr std::string_view kPositionHeader = "frame,time,joint,x,y,z";

// Fields of one line; a quoted field may hold commas and doubled quotes.
bool split_line(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return !quoted;
}

}  // namespace

WorldSeries read_world_csv(std::string_view text, const std::string& source) {
  WorldSeries series;
  std::size_t pos = 0;
  std::size_t line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    const auto end = text.find('\n', pos);
    line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return true;
  };
  std::string_view line;
  if (!next_line(line)) throw InputError(in_file(source, "empty file: expected a world-matrix CSV header"));
  if (line == kPositionHeader) {
    series.positions_only = true;
  } else if (line != kMatrixHeader) {
    throw InputError(at_position(source, 1, 1, "not a posec world CSV: the header must be \"" +
                                                   std::string(kMatrixHeader) + "\" or \"" +
                                                   std::string(kPositionHeader) + "\""));
  }
  const std::size_t numbers = series.positions_only ? 3 : 16;
  std::map<std::string, std::size_t, std::less<>> joint_index;
  std::vector<std::string> fields;
  std::vector<std::pair<std::size_t, Affine>> rows;  // (joint, matrix) in file order
  std::vector<std::size_t> row_frames;
  std::vector<std::size_t> row_lines;
  std::size_t max_frame = 0;
  while (next_line(line)) {
    if (line.empty()) continue;
    if (!split_line(line, fields)) throw InputError(at_position(source, line_number, 1, "unterminated quoted field"));
    if (fields.size() != 3 + numbers) {
      throw InputError(at_position(source, line_number, 1, "expected " + std::to_string(3 + numbers) +
                                                               " fields, got " + std::to_string(fields.size())));
    }
    double values[19];
    std::size_t column = 1;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (k == 2) {
        column += fields[k].size() + 1;
        continue;
      }
      const std::string& f = fields[k];
      const auto r = fast_float::from_chars(f.data(), f.data() + f.size(), values[k]);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(values[k])) {
        throw InputError(at_position(source, line_number, column, "expected a finite number, got \"" + shown(f) + "\""));
      }
      column += f.size() + 1;
    }
    if (values[0] < 0 || values[0] != std::floor(values[0])) {
      throw InputError(at_position(source, line_number, 1, "frame must be a whole number"));
    }
    // Frames come in order, each at most one past the last: a frame number far ahead would claim
    // memory for frames the file does not have.
    const double next = rows.empty() ? 0.0 : static_cast<double>(max_frame) + 1.0;
    if (values[0] > next) {
      throw InputError(at_position(source, line_number, 1, "frame " + fields[0] + " follows frame " +
                                                               (rows.empty() ? std::string("none") : std::to_string(max_frame)) +
                                                               "; frames must come in order without gaps"));
    }
    const auto frame = static_cast<std::size_t>(values[0]);
    // Every row of a frame gives its time: the first says it, the others must agree.
    if (frame == series.times.size()) {
      series.times.push_back(values[1]);
    } else if (values[1] != series.times[frame]) {
      throw InputError(at_position(source, line_number, fields[0].size() + 2,
                                   "time " + fields[1] + " differs from frame " + fields[0] + "'s first row (" +
                                       format_number(series.times[frame]) + ")"));
    }
    if (fields[2].empty()) {
      throw InputError(at_position(source, line_number, fields[0].size() + fields[1].size() + 3, "empty joint name"));
    }
    auto [it, inserted] = joint_index.emplace(fields[2], series.joints.size());
    if (inserted) series.joints.push_back(fields[2]);
    Affine m;
    if (series.positions_only) {
      m(0, 3) = values[3];
      m(1, 3) = values[4];
      m(2, 3) = values[5];
    } else {
      for (int k = 0; k < 12; ++k) m.m[k] = values[3 + k];
    }
    rows.emplace_back(it->second, m);
    row_frames.push_back(frame);
    row_lines.push_back(line_number);
    max_frame = std::max(max_frame, frame);
  }
  if (rows.empty()) throw InputError(in_file(source, "no rows after the header"));
  series.frames = max_frame + 1;
  if (series.frames > rows.size()) {
    throw InputError(in_file(source, "frame numbers run to " + std::to_string(max_frame) + " but there are only " +
                                         std::to_string(rows.size()) + " rows"));
  }
  const std::size_t n = series.joints.size();
  series.world.assign(series.frames * n, Affine{});
  std::vector<bool> seen(series.frames * n, false);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t slot = row_frames[r] * n + rows[r].first;
    if (seen[slot]) {
      throw InputError(at_position(source, row_lines[r], 1, "joint \"" + series.joints[rows[r].first] +
                                                                "\" appears twice in frame " + std::to_string(row_frames[r])));
    }
    seen[slot] = true;
    series.world[slot] = rows[r].second;
  }
  for (std::size_t slot = 0; slot < seen.size(); ++slot) {
    if (!seen[slot]) {
      throw InputError(in_file(source, "joint \"" + series.joints[slot % n] + "\" is missing from frame " +
                                           std::to_string(slot / n)));
    }
  }
  return series;
}

}  // namespace posec

#include "posec/formats/format_table.hpp"

namespace posec {

void check_world_csv_file(InputStream& input, std::string head, const CheckOptions& /*options*/) {
  input.read_rest(head);
  (void)read_world_csv(head, input.display_name());
}

}  // namespace posec
