// Reads pose CSV: a header of DoF names (optionally led by `time` or `frame`), one row per frame.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>

#include <fast_float/fast_float.h>

#include "base/suggest.hpp"
#include "formats/line_pieces.hpp"
#include "formats/plain_decimal.hpp"
#include "formats/pose_finish.hpp"
#include "formats/shown_text.hpp"
#include "formats/text_window.hpp"
#include "posec/base/number_format.hpp"
#include "posec/base/parallel.hpp"
#include "posec/formats/pose_reader.hpp"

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
void split(const Line& line, const std::string& source, std::vector<Field>& fields) {
  fields.clear();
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

// Reads the header, then the rows a piece at a time, as the text arrives. Values are in the file's
// units (angles in the skeleton's); `rest` fills empty cells. Without a skeleton only the shape and
// the numbers are checked.
class PoseCsvReader {
 public:
  PoseCsvReader(TextWindow text, std::string source, const Skeleton* skeleton, std::vector<double> rest,
                ProblemList* keep_going, unsigned threads, std::size_t chunk_bytes)
      : text_(std::move(text)),
        source_(std::move(source)),
        rest_(std::move(rest)),
        keep_going_(keep_going),
        threads_(resolve_threads(threads)),
        chunk_bytes_(chunk_bytes) {
    Line line;
    bool have_header = false;
    while (next_line(line)) {
      // A UTF-8 byte order mark, as spreadsheets write, is not part of the first name.
      if (line.number == 1 && line.text.starts_with("\xEF\xBB\xBF")) line.text.remove_prefix(3);
      if (is_blank(line.text)) continue;
      have_header = true;
      break;
    }
    if (!have_header) throw InputError(in_file(source_, "empty pose file: expected a header of DoF names"));
    parsed_.header_line = line.number;
    std::vector<Field> header;
    split(line, source_, header);
    columns_in_row_ = header.size();
    if (header[0].value() == "time" || header[0].value() == "frame") {
      parsed_.index = header[0].value() == "time" ? IndexColumn::Time : IndexColumn::Frame;
      first_ = 1;
    }
    std::vector<std::string> names;
    if (skeleton != nullptr) {
      for (const Dof& dof : skeleton->dofs()) names.push_back(dof.full_name);
    }
    std::vector<bool> used(skeleton ? skeleton->dofs().size() : 0, false);
    for (std::size_t c = first_; c < header.size(); ++c) {
      const std::string name(header[c].value());
      if (name.empty()) {
        throw InputError(at_position(source_, line.number, header[c].column, "empty column name"));
      }
      if (skeleton == nullptr) {
        parsed_.columns.push_back(-1);
        continue;
      }
      const auto index = skeleton->find_dof(name);
      if (!index) {
        std::string hint = suggestion_suffix(name, names);
        if (c == 0 && hint.empty() && (name == "Time" || name == "Frame" || name == "t")) {
          hint = " (a leading index column is named \"time\" or \"frame\")";
        }
        const Diagnostic error = at_position(source_, line.number, header[c].column,
                                             "unknown DoF \"" + shown(name) + "\"" + hint);
        if (keep_going_ == nullptr) throw InputError(error);
        keep_going_->add(error);
        parsed_.columns.push_back(-1);
        continue;
      }
      if (used[*index]) {
        throw InputError(at_position(source_, line.number, header[c].column,
                                     "DoF \"" + shown(name) + "\" is listed twice"));
      }
      used[*index] = true;
      parsed_.columns.push_back(static_cast<std::int64_t>(*index));
    }
  }

  // Replaces `values` with up to kPieceFrames more rows and returns their count; 0 at the end, once
  // the file has been found to hold at least one row.
  std::size_t next(FrameValues& values) {
    if (threads_ > 1) {
      if (const auto count = next_in_parallel(values)) return *count;
    }
    const std::size_t n = rest_.size();
    values.resize(kPieceFrames * n);
    std::size_t count = 0;
    Line line;
    while (count < kPieceFrames && next_line(line)) {
      if (is_blank(line.text)) continue;
      if (keep_going_ == nullptr) {
        read_row(line, values.data() + count * n);
      } else {
        try {
          read_row(line, values.data() + count * n);
        } catch (const InputError& error) {
          // The row is left out, and the reading goes on.
          for (const Diagnostic& d : error.diagnostics()) keep_going_->add(d);
          rows_left_out_ = true;
          continue;
        }
      }
      parsed_.row_lines.push_back(line.number);
      ++count;
    }
    values.resize(count * n);
    if (count == 0 && parsed_.row_lines.empty() && !saw_rows_) {
      throw InputError(at_position(source_, parsed_.header_line, 1, "no frames after the header"));
    }
    return count;
  }

  [[nodiscard]] const ParsedCsv& parsed() const { return parsed_; }
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] std::uint64_t bytes_read() const { return text_.consumed() + position_; }
  [[nodiscard]] ProblemList* keep_going() const { return keep_going_; }
  [[nodiscard]] bool rows_left_out() const { return rows_left_out_; }

 private:
  static constexpr std::size_t kPieceFrames = 1024;
  // A thread's chunk of text when rows are parsed on several: about a serial piece's rows of
  // mocap; none shorter than kSmallestChunk.
  static constexpr std::size_t kChunkBytes = std::size_t{256} << 10;
  static constexpr std::size_t kSmallestChunk = std::size_t{16} << 10;

  // One row into `frame` (n values): its index, if any, into parsed_.index_values.
  void read_row(const Line& line, double* const frame) {
    saw_rows_ = true;
    double index = 0.0;
    parse_row(line, frame, fields_, index);
    if (parsed_.index != IndexColumn::None) parsed_.index_values.push_back(index);
  }

  // One row into `frame` (n values), and its index column's value, if any, into `index`; `fields`
  // is scratch. Reads nothing of the reader's state but the header's.
  void parse_row(const Line& line, double* const frame, std::vector<Field>& fields, double& index) const {
    if (parse_plain_row(line.text, frame, index)) return;
    split(line, source_, fields);
    if (fields.size() != columns_in_row_) {
      throw InputError(at_position(source_, line.number, 1,
                                   "expected " + std::to_string(columns_in_row_) +
                                       " fields as in the header, got " + std::to_string(fields.size())));
    }
    std::copy(rest_.begin(), rest_.end(), frame);
    if (parsed_.index != IndexColumn::None) {
      if (fields[0].value().empty()) {
        throw InputError(at_position(source_, line.number, fields[0].column,
                                     std::string("missing ") + (parsed_.index == IndexColumn::Time ? "time" : "frame")));
      }
      index = parse_number(fields[0], line, source_);
    }
    for (std::size_t c = first_; c < fields.size(); ++c) {
      if (fields[c].value().empty()) continue;  // the DoF's rest value
      const double value = parse_number(fields[c], line, source_);
      const std::int64_t dof = parsed_.columns[c - first_];
      if (dof >= 0) frame[static_cast<std::size_t>(dof)] = value;
    }
  }

  // A row of plain numbers and empty cells read straight from the text, with the same numbers and
  // rules as split and parse_number: splitting into fields built a string for each. Anything else —
  // a quote, a field that is not a finite number, a wrong count — returns false, and the general
  // path reads the row again and says what is wrong.
  bool parse_plain_row(std::string_view s, double* const frame, double& index) const {
    std::copy(rest_.begin(), rest_.end(), frame);
    const char* p = s.data();
    const char* const end = p + s.size();
    for (std::size_t c = 0;; ++c) {
      if (c == columns_in_row_) return false;  // more fields than the header's
      while (p != end && (*p == ' ' || *p == '\t')) ++p;
      const bool empty = p == end || *p == ',';
      if (!empty) {
        if (*p == '+' && end - p > 1 && p[1] != '-' && p[1] != '+') ++p;
        double value = 0.0;
        if (const char* after = read_plain_decimal(p, end, value)) {
          p = after;
        } else {
          const auto result = fast_float::from_chars(p, end, value);
          if (result.ec != std::errc() || !std::isfinite(value)) return false;
          p = result.ptr;
        }
        while (p != end && (*p == ' ' || *p == '\t')) ++p;
        if (p != end && *p != ',') return false;
        if (c < first_) {
          index = value;
        } else if (const std::int64_t dof = parsed_.columns[c - first_]; dof >= 0) {
          frame[static_cast<std::size_t>(dof)] = value;
        }
      } else if (c < first_) {
        return false;  // a missing time or frame
      }
      if (p == end) return c + 1 == columns_in_row_;
      ++p;  // the comma
    }
  }

  // The rows of the next chunk of whole lines: a stretch of text is split at line feeds into a
  // chunk a thread, each parsed on its own, and the chunks are then handed out in order, each
  // chunk's vector itself (no copy: the caller's goes back to be refilled). Nothing, and nothing
  // taken, where the stretch is too short to split, a line is longer than a stretch, or any chunk
  // fails: the serial reader then takes the text from here, so that errors, their lines and the
  // rows a keep-going read leaves out are exactly its own, for any number of threads. (Chunks of
  // blank lines only are taken, and give nothing either.)
  std::optional<std::size_t> next_in_parallel(FrameValues& values) {
    if (handed_ == parsed_chunks_ && !parse_stretch()) return std::nullopt;
    const std::size_t n = rest_.size();
    while (handed_ < parsed_chunks_) {
      CsvChunk& chunk = chunks_[handed_++];
      parsed_.index_values.insert(parsed_.index_values.end(), chunk.index_values.begin(), chunk.index_values.end());
      for (const std::size_t line : chunk.row_lines) parsed_.row_lines.push_back(line_number_ + line);
      line_number_ += chunk.lines;
      const std::size_t rows = n == 0 ? 0 : chunk.values.size() / n;
      if (rows == 0) continue;
      saw_rows_ = true;
      values.swap(chunk.values);
      return rows;
    }
    return std::nullopt;  // blank lines only: the serial reader says what follows
  }

  // Parses the next stretch's chunks, all or none (false).
  bool parse_stretch() {
    const std::size_t step = threads_ * (chunk_bytes_ != 0 ? chunk_bytes_ : kChunkBytes);
    std::string_view rest = text_.view().substr(position_);
    while (rest.size() < step && !text_.complete()) {
      text_.consume(position_);
      position_ = 0;
      text_.read_more(step);
      rest = text_.view();
    }
    std::size_t cut = std::min(step, rest.size());
    if (cut < rest.size()) {
      const std::size_t feed = rest.find('\n', cut);
      if (feed == std::string_view::npos && !text_.complete()) return false;
      cut = feed == std::string_view::npos ? rest.size() : feed + 1;
    }
    if (cut < (chunk_bytes_ != 0 ? 1 : 2 * kSmallestChunk)) return false;
    cut_at_line_feeds(rest.substr(0, cut), cut / threads_ + 1, threads_, pieces_);
    const std::size_t count = pieces_.size();
    chunks_.resize(std::max(chunks_.size(), count));
    for (std::size_t c = 0; c < count; ++c) chunks_[c].text = pieces_[c];
    std::atomic<bool> failed{false};
    parallel_for(count, threads_, [&](std::size_t c) {
      if (!parse_chunk(chunks_[c])) failed = true;
    });
    if (failed) return false;
    position_ += cut;
    parsed_chunks_ = count;
    handed_ = 0;
    return true;
  }

  // A stretch of whole lines parsed on its own: its rows, their index values and their lines
  // (counted from the chunk's first, 1), the lines it holds.
  struct CsvChunk {
    std::string_view text;
    FrameValues values;
    std::vector<double> index_values;
    std::vector<std::size_t> row_lines;
    std::size_t lines = 0;
    std::vector<Field> fields;
  };

  // Parses one chunk's rows; false at the first row that is not right (the serial reader will say
  // what is wrong).
  bool parse_chunk(CsvChunk& chunk) const {
    chunk.values.clear();
    chunk.index_values.clear();
    chunk.row_lines.clear();
    const std::size_t n = rest_.size();
    LineCursor cursor{chunk.text};
    std::string_view raw;
    while (cursor.next(raw)) {
      if (is_blank(raw)) continue;
      chunk.values.resize(chunk.values.size() + n);
      double index = 0.0;
      try {
        parse_row({raw, 0}, chunk.values.data() + chunk.values.size() - n, chunk.fields, index);
      } catch (const InputError&) {
        return false;
      }
      if (parsed_.index != IndexColumn::None) chunk.index_values.push_back(index);
      chunk.row_lines.push_back(cursor.line_number);
    }
    chunk.lines = cursor.line_number;
    return true;
  }

  // The next line (LF or CRLF) of the text, read in as needed; its view lasts until the next call.
  bool next_line(Line& line) {
    while (true) {
      const std::string_view rest = text_.view().substr(position_);
      const auto end = rest.find('\n');
      if (end == std::string_view::npos && !text_.complete()) {
        text_.consume(position_);
        position_ = 0;
        text_.read_more();
        continue;
      }
      if (rest.empty()) return false;
      std::string_view raw = rest.substr(0, end);
      position_ += end == std::string_view::npos ? rest.size() : end + 1;
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      line = {raw, ++line_number_};
      return true;
    }
  }

  TextWindow text_;
  std::string source_;
  std::vector<double> rest_;
  std::size_t position_ = 0;  // into text_.view()
  std::size_t line_number_ = 0;
  ParsedCsv parsed_;
  std::size_t first_ = 0;  // the first DoF column
  std::size_t columns_in_row_ = 0;
  std::vector<Field> fields_;
  ProblemList* keep_going_;
  bool saw_rows_ = false;  // a row was read, even one left out for its errors
  bool rows_left_out_ = false;
  unsigned threads_;
  std::size_t chunk_bytes_;  // 0: kChunkBytes
  std::vector<std::string_view> pieces_;
  std::vector<CsvChunk> chunks_;  // kept for their vectors' capacity
  std::size_t parsed_chunks_ = 0;  // of chunks_, parsed from the last stretch
  std::size_t handed_ = 0;         // of them, handed out
};

// The rate of evenly spaced times from 0 that are exactly what a writer makes of it, frame / fps
// for a whole fps or frame · period; else none.
std::optional<FrameRate> exact_rate(const std::vector<double>& v, double spacing) {
  if (v.front() != 0.0) return std::nullopt;
  const double whole = std::round(1.0 / spacing);
  const FrameRate candidates[] = {FrameRate::per_second(std::max(whole, 1.0)), FrameRate::period(v[1])};
  for (const FrameRate& rate : candidates) {
    bool exact = true;
    for (std::size_t i = 0; i < v.size() && exact; ++i) exact = v[i] == rate.time(i);
    if (exact) return rate;
  }
  return std::nullopt;
}

// Checks the index column and derives the frame rate from times: the rate a writer made them from
// when they are exactly its times (so that the rate comes back with its digits), else 1/spacing,
// snapped to the nearest whole number when within 1e-4 of it.
FrameRate check_index(const ParsedCsv& parsed, const std::string& source, FrameRate rate) {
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
    const double fps = 1.0 / spacing;
    if (!(fps >= kMinFps && fps <= kMaxFps)) {
      throw InputError(at_position(source, parsed.row_lines[1], 1,
                                   "times " + format_number(spacing) + " s apart make a frame rate outside " +
                                       format_number(kMinFps) + " to " + format_number(kMaxFps)));
    }
    if (const std::optional<FrameRate> exact = exact_rate(v, spacing)) return *exact;
    if (fps >= 0.5 && std::abs(fps - std::round(fps)) <= 1e-4) return FrameRate::per_second(std::round(fps));  // never to 0
    return FrameRate::period(spacing);
  }
  return rate;
}

// check_index once every row is read. A reader that went on past bad rows reports the index's
// problem with the others, and none when rows were left out (their absence would be one).
FrameRate checked_index(const PoseCsvReader& reader, FrameRate rate) {
  ProblemList* const keep_going = reader.keep_going();
  if (keep_going == nullptr) return check_index(reader.parsed(), reader.source(), rate);
  if (reader.rows_left_out()) return rate;
  try {
    return check_index(reader.parsed(), reader.source(), rate);
  } catch (const InputError& error) {
    for (const Diagnostic& d : error.diagnostics()) keep_going->add(d);
    return rate;
  }
}

class PoseCsvStream final : public PoseStream {
 public:
  PoseCsvStream(TextWindow text, std::string source, const Skeleton& skeleton, const PoseReadOptions& options,
                const Warnings& warnings)
      : reader_(std::move(text), source, &skeleton, skeleton.rest_pose(), options.keep_going, options.threads,
                options.chunk_bytes),
        finisher_(skeleton, std::move(source), warnings),
        options_(options) {}

  [[nodiscard]] const std::string& source() const override { return reader_.source(); }
  std::size_t next(FrameValues& values) override {
    const std::size_t count = reader_.next(values);
    if (count == 0) {
      ended_ = true;
      rate_ = checked_index(reader_, FrameRate::per_second(options_.default_fps));
      if (options_.fps_override) rate_ = FrameRate::per_second(*options_.fps_override);
      return 0;
    }
    finisher_.finish(values, frames_, [this](std::size_t frame, std::string message) {
      return locate(frame, std::move(message));
    });
    frames_ += count;
    return count;
  }
  // Without a time column the rate is the default (or --fps's) from the first row on.
  [[nodiscard]] FrameRate rate() const override {
    if (!ended_ && frames_ > 0 && reader_.parsed().index != IndexColumn::Time) {
      return options_.fps_override ? FrameRate::per_second(*options_.fps_override)
                                   : FrameRate::per_second(options_.default_fps);
    }
    return rate_;
  }
  [[nodiscard]] bool rate_final() const override {
    return ended_ || (frames_ > 0 && reader_.parsed().index != IndexColumn::Time);
  }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return at_position(reader_.source(), reader_.parsed().row_lines.at(frame), 1, std::move(message));
  }
  [[nodiscard]] std::uint64_t bytes_read() const override { return reader_.bytes_read(); }

 private:
  PoseCsvReader reader_;
  FrameFinisher finisher_;
  PoseReadOptions options_;
  std::size_t frames_ = 0;
  bool ended_ = false;
  FrameRate rate_ = FrameRate::per_second(30.0);
};

}  // namespace

std::unique_ptr<PoseStream> open_pose_csv_stream(InputStream& input, std::string head, const Skeleton& skeleton,
                                                 const PoseReadOptions& options, const Warnings& warnings) {
  return std::make_unique<PoseCsvStream>(TextWindow(input, std::move(head)), input.display_name(), skeleton,
                                         options, warnings);
}

Clip read_pose_csv(std::string_view text, const std::string& source, const Skeleton& skeleton,
                   const PoseReadOptions& options, const Warnings& warnings) {
  PoseCsvStream stream(TextWindow(text), source, skeleton, options, warnings);
  return read_all(stream, skeleton.dof_count());
}

namespace {
void check_structure(TextWindow window, const std::string& source, ProblemList* keep_going, unsigned threads) {
  PoseCsvReader reader(std::move(window), source, nullptr, {}, keep_going, threads, 0);
  FrameValues values;
  while (reader.next(values) != 0) {
  }
  (void)checked_index(reader, FrameRate::per_second(30.0));
}
}  // namespace

void check_pose_csv_structure(std::string_view text, const std::string& source) {
  check_structure(TextWindow(text), source, nullptr, 1);
}

void check_pose_csv_structure(InputStream& input, std::string head, ProblemList* keep_going, unsigned threads) {
  check_structure(TextWindow(input, std::move(head)), input.display_name(), keep_going, threads);
}

}  // namespace posec
