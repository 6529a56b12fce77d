// Reads posec's world-matrix and positions CSV back, for `diff` and golden files.
#include <fast_float/fast_float.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>

#include "formats/line_pieces.hpp"
#include "formats/shown_text.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/world_csv.hpp"
#include "posec/base/number_format.hpp"
#include "posec/base/parallel.hpp"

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

// The rows of a world CSV in file order, as one or several threads parsed them, taken one by one:
// the checks that depend on the rows before (frame order, each frame's time, joint names), then,
// once all are in, the matrices in place and the checks of the whole.
class RowAssembler {
 public:
  RowAssembler(const std::string& source, WorldSeries& series) : source_(source), series_(series) {}

  // One row: its 3 + 3 or 3 + 16 fields' numbers (values[2], the joint's, unused) and the texts of
  // its frame, time and joint fields.
  void add(const double* values, std::string_view frame_text, std::string_view time_text, std::string_view joint,
           std::size_t line_number) {
    if (values[0] < 0 || values[0] != std::floor(values[0])) {
      throw InputError(at_position(source_, line_number, 1, "frame must be a whole number"));
    }
    // Frames come in order, each at most one past the last: a frame number far ahead would claim
    // memory for frames the file does not have.
    const double next = rows_.empty() ? 0.0 : static_cast<double>(max_frame_) + 1.0;
    if (values[0] > next) {
      throw InputError(at_position(source_, line_number, 1, "frame " + std::string(frame_text) + " follows frame " +
                                                                (rows_.empty() ? std::string("none") : std::to_string(max_frame_)) +
                                                                "; frames must come in order without gaps"));
    }
    const auto frame = static_cast<std::size_t>(values[0]);
    // Every row of a frame gives its time: the first says it, the others must agree.
    if (frame == series_.times.size()) {
      series_.times.push_back(values[1]);
    } else if (values[1] != series_.times[frame]) {
      throw InputError(at_position(source_, line_number, frame_text.size() + 2,
                                   "time " + std::string(time_text) + " differs from frame " + std::string(frame_text) +
                                       "'s first row (" + format_number(series_.times[frame]) + ")"));
    }
    if (joint.empty()) {
      throw InputError(at_position(source_, line_number, frame_text.size() + time_text.size() + 3, "empty joint name"));
    }
    // Rows come joint after joint in the same order each frame: the joint after the last row's is
    // tried before the names are looked up.
    std::size_t index = rows_.empty() ? 0 : rows_.back().joint + 1;
    if (index >= series_.joints.size() || series_.joints[index] != joint) index = 0;
    if (index >= series_.joints.size() || series_.joints[index] != joint) {
      auto it = joint_index_.find(joint);
      if (it == joint_index_.end()) {
        it = joint_index_.emplace(std::string(joint), series_.joints.size()).first;
        series_.joints.emplace_back(joint);
      }
      index = it->second;
    }
    Affine m;
    if (series_.positions_only) {
      m(0, 3) = values[3];
      m(1, 3) = values[4];
      m(2, 3) = values[5];
    } else {
      for (int k = 0; k < 12; ++k) m.m[k] = values[3 + k];
    }
    rows_.push_back({index, frame, line_number, m});
    max_frame_ = std::max(max_frame_, frame);
  }

  void finish() {
    WorldSeries& series = series_;  // filled here
    if (rows_.empty()) throw InputError(in_file(source_, "no rows after the header"));
    series.frames = max_frame_ + 1;
    if (series.frames > rows_.size()) {
      throw InputError(in_file(source_, "frame numbers run to " + std::to_string(max_frame_) + " but there are only " +
                                            std::to_string(rows_.size()) + " rows"));
    }
    const std::size_t n = series.joints.size();
    series.world.assign(series.frames * n, Affine{});
    std::vector<bool> seen(series.frames * n, false);
    for (const Row& row : rows_) {
      const std::size_t slot = row.frame * n + row.joint;
      if (seen[slot]) {
        throw InputError(at_position(source_, row.line, 1, "joint \"" + series.joints[row.joint] +
                                                               "\" appears twice in frame " + std::to_string(row.frame)));
      }
      seen[slot] = true;
      series.world[slot] = row.matrix;
    }
    for (std::size_t slot = 0; slot < seen.size(); ++slot) {
      if (!seen[slot]) {
        throw InputError(in_file(source_, "joint \"" + series.joints[slot % n] + "\" is missing from frame " +
                                              std::to_string(slot / n)));
      }
    }
  }

 private:
  struct Row {
    std::size_t joint, frame, line;
    Affine matrix;
  };
  const std::string& source_;
  WorldSeries& series_;
  std::map<std::string, std::size_t, std::less<>> joint_index_;
  std::vector<Row> rows_;  // in file order
  std::size_t max_frame_ = 0;
};

// A field as a finite number, all of it.
bool parse_finite(std::string_view field, double& value) {
  const auto r = fast_float::from_chars(field.data(), field.data() + field.size(), value);
  return r.ec == std::errc() && r.ptr == field.data() + field.size() && std::isfinite(value);
}

// The data lines one at a time, each checked as it comes: the error is the first line's that fails.
void read_rows(LineCursor cursor, std::size_t numbers, const std::string& source, RowAssembler& rows) {
  std::vector<std::string> fields;
  std::string_view line;
  while (cursor.next(line)) {
    if (line.empty()) continue;
    if (!split_line(line, fields)) throw InputError(at_position(source, cursor.line_number, 1, "unterminated quoted field"));
    if (fields.size() != 3 + numbers) {
      throw InputError(at_position(source, cursor.line_number, 1, "expected " + std::to_string(3 + numbers) +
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
      if (!parse_finite(f, values[k])) {
        throw InputError(at_position(source, cursor.line_number, column, "expected a finite number, got \"" + shown(f) + "\""));
      }
      column += f.size() + 1;
    }
    rows.add(values, fields[0], fields[1], fields[2], cursor.line_number);
  }
}

// A stretch of whole lines whose fields are parsed on one thread of several: per data line its
// numbers, the texts of its first three fields, and its line (counted from the stretch's first, 1).
struct ParsedChunk {
  std::string_view text;
  std::vector<double> values;  // 3 + numbers a row
  std::vector<std::string_view> texts;  // frame, time, joint a row
  std::vector<std::size_t> row_lines;
  std::size_t lines = 0;
};

// Parses a chunk's lines; false at the first that has a quoted field (which needs the serial
// reader's unescaping) or is not right (whose error the serial reader gives).
bool parse_chunk(ParsedChunk& chunk, std::size_t numbers) {
  LineCursor cursor{chunk.text};
  std::string_view line;
  std::string_view fields[19];
  while (cursor.next(line)) {
    if (line.empty()) continue;
    if (line.find('"') != std::string_view::npos) return false;
    std::size_t count = 0;
    for (std::size_t begin = 0;; ++count) {
      const std::size_t comma = line.find(',', begin);
      if (count == 3 + numbers) return false;
      fields[count] = line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin);
      if (comma == std::string_view::npos) break;
      begin = comma + 1;
    }
    if (count + 1 != 3 + numbers) return false;
    for (std::size_t k = 0; k < 3 + numbers; ++k) {
      double value = 0.0;
      if (k != 2 && !parse_finite(fields[k], value)) return false;
      chunk.values.push_back(value);
    }
    chunk.texts.insert(chunk.texts.end(), {fields[0], fields[1], fields[2]});
    chunk.row_lines.push_back(cursor.line_number);
  }
  chunk.lines = cursor.line_number;
  return true;
}

// The data lines parsed on several threads, a chunk each, then taken in order; false (and nothing
// taken) where any chunk has a line the serial reader must see.
bool read_rows_in_parallel(LineCursor cursor, std::size_t numbers, unsigned threads, RowAssembler& rows) {
  constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
  const std::string_view body = cursor.text.substr(cursor.pos);
  std::vector<std::string_view> pieces;
  cut_at_line_feeds(body, kChunkBytes, SIZE_MAX, pieces);
  std::vector<ParsedChunk> chunks(pieces.size());
  for (std::size_t c = 0; c < pieces.size(); ++c) chunks[c].text = pieces[c];
  std::atomic<bool> failed{false};
  parallel_for(chunks.size(), threads, [&](std::size_t c) {
    if (!failed && !parse_chunk(chunks[c], numbers)) failed = true;
  });
  if (failed) return false;
  std::size_t first_line = cursor.line_number;
  for (ParsedChunk& chunk : chunks) {
    for (std::size_t r = 0; r < chunk.row_lines.size(); ++r) {
      rows.add(chunk.values.data() + r * (3 + numbers), chunk.texts[3 * r], chunk.texts[3 * r + 1],
               chunk.texts[3 * r + 2], first_line + chunk.row_lines[r]);
    }
    first_line += chunk.lines;
    chunk = {};  // its numbers are in the rows now
  }
  return true;
}

}  // namespace

WorldSeries read_world_csv(std::string_view text, const std::string& source, unsigned threads) {
  WorldSeries series;
  LineCursor cursor{text};
  std::string_view line;
  if (!cursor.next(line)) throw InputError(in_file(source, "empty file: expected a world-matrix CSV header"));
  if (line == kPositionHeader) {
    series.positions_only = true;
  } else if (line != kMatrixHeader) {
    throw InputError(at_position(source, 1, 1, "not a posec world CSV: the header must be \"" +
                                                   std::string(kMatrixHeader) + "\" or \"" +
                                                   std::string(kPositionHeader) + "\""));
  }
  const std::size_t numbers = series.positions_only ? 3 : 16;
  // Where a line's fields need the serial reader (a quote, an error), it reads them all again:
  // the first error in file order is then its own, for any number of threads.
  const unsigned workers = resolve_threads(threads);
  RowAssembler rows(source, series);
  const bool long_text = text.size() - cursor.pos >= (std::size_t{2} << 20);
  if (workers <= 1 || !long_text || !read_rows_in_parallel(cursor, numbers, workers, rows)) {
    read_rows(cursor, numbers, source, rows);
  }
  rows.finish();
  return series;
}

}  // namespace posec

#include "posec/formats/format_table.hpp"

namespace posec {

void check_world_csv_file(InputStream& input, std::string head, const CheckOptions& options) {
  input.read_rest(head);
  (void)read_world_csv(head, input.display_name(), options.read.threads);
}

}  // namespace posec
