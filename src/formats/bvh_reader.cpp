// BVH reader: HIERARCHY by a small tokenizer with an explicit stack (no recursion over the file's
// depth), MOTION in one pass over the buffer straight into the frames × channels array (plain
// decimals by the reader itself, any other number by fast_float).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <numbers>
#include <optional>
#include <set>

#include <fast_float/fast_float.h>

#include "base/huge_pages.hpp"
#include "base/suggest.hpp"
#include "formats/bvh_frame_sink.hpp"
#include "formats/line_pieces.hpp"
#include "formats/shown_text.hpp"
#include "formats/text_window.hpp"
#include "posec/base/parallel.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

enum class BvhChannel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

const std::vector<std::string> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                "Xrotation", "Yrotation", "Zrotation"};
const std::vector<std::string> kKeywords = {"HIERARCHY", "ROOT", "JOINT", "End", "OFFSET",
                                            "CHANNELS", "MOTION", "{", "}"};

std::optional<BvhChannel> parse_channel(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i) {
    if (kChannelNames[i] == name) return static_cast<BvhChannel>(i);
  }
  return std::nullopt;
}

// Whether text is well-formed UTF-8 (no overlong forms, no surrogates, nothing past U+10FFFF);
// returns the offset of the first bad byte, or npos.
std::size_t invalid_utf8_at(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = 0;
    std::uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2;
      code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3;
      code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4;
      code = c & 0x07;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xC0) != 0x80) return i;
      code = (code << 6) | (d & 0x3F);
    }
    static const std::uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return std::string_view::npos;
}

// Thrown when the hierarchy runs past the text read so far: read more and parse again.
struct NeedMoreText {};
// Thrown when a piece's rows need more room than its stretch of the frame array: more lines than
// line feeds (lone CRs). The piece is parsed again in place.
struct StretchFull {};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

struct Token {
  std::string_view text;
  std::size_t line = 0;
  std::size_t column = 0;
};

// Walks the text keeping line and column; the hierarchy's grammar is whitespace-separated tokens,
// except names, which run to the end of their line.
class Cursor {
 public:
  // `complete`: text is the whole input; otherwise reaching its end throws NeedMoreText.
  Cursor(std::string_view text, const std::string& source, bool complete)
      : text_(text), source_(source), complete_(complete) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // a UTF-8 byte order mark
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) advance();
    need_more_at_end();
  }
  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  Token next() {
    skip_space();
    Token token{{}, line_, column()};
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    need_more_at_end();
    token.text = text_.substr(start, pos_ - start);
    return token;
  }
  Token peek() {
    const std::size_t pos = pos_;
    const std::size_t line = line_;
    const std::size_t line_start = line_start_;
    Token token = next();
    pos_ = pos;
    line_ = line;
    line_start_ = line_start;
    return token;
  }
  // The rest of the current line, trimmed: a joint name may hold spaces.
  Token rest_of_line() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    Token token{{}, line_, column()};
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    need_more_at_end();
    std::string_view name = text_.substr(start, pos_ - start);
    while (!name.empty() && is_blank(name.back())) name.remove_suffix(1);
    token.text = name;
    return token;
  }
  double number(const char* what) {
    const Token token = next();
    if (token.text.empty()) fail(token, std::string("expected ") + what + ", got the end of the file");
    double value = 0.0;
    if (!parse_double(token.text, value)) {
      fail(token, std::string("expected ") + what + ", got \"" + shown(token.text) + "\"");
    }
    if (!std::isfinite(value)) fail(token, "\"" + shown(token.text) + "\" is not a finite number");
    return value;
  }

  [[noreturn]] void fail(const Token& token, std::string message) const {
    throw InputError(at_position(source_, token.line, token.column, std::move(message)));
  }
  [[noreturn]] void fail_here(std::string message) {
    throw InputError(at_position(source_, line_, column(), std::move(message)));
  }

  static bool parse_double(std::string_view text, double& value) {
    if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
    const auto result = fast_float::from_chars(text.data(), text.data() + text.size(), value);
    return result.ec == std::errc() && result.ptr == text.data() + text.size();
  }

  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] std::size_t line() const { return line_; }
  [[nodiscard]] std::size_t column() const { return pos_ - line_start_ + 1; }
  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  void need_more_at_end() const {
    if (!complete_ && pos_ >= text_.size()) throw NeedMoreText{};
  }
  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    } else if (text_[pos_] == '\r' && (pos_ + 1 >= text_.size() || text_[pos_ + 1] != '\n')) {
      ++line_;  // a lone CR ends a line too
      line_start_ = pos_ + 1;
    }
    ++pos_;
  }

  std::string_view text_;
  const std::string& source_;
  bool complete_ = true;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;
};

struct RawJoint {
  std::string name;
  int parent = -1;
  bool end_site = false;
  bool has_offset = false;
  glm::dvec3 offset{0.0};
  std::vector<BvhChannel> channels;
  std::size_t line = 0;
  std::size_t column = 0;
};

std::string raw_name(const std::vector<RawJoint>& joints, int index) {
  const RawJoint& joint = joints[static_cast<std::size_t>(index)];
  return joint.end_site ? std::string("End Site") : joint.name;
}

void expect(Cursor& cursor, std::string_view what, const char* context) {
  const Token token = cursor.next();
  if (token.text != what) {
    cursor.fail(token, "expected \"" + shown(what) + "\" " + context + ", got " +
                           (token.text.empty() ? std::string("the end of the file")
                                               : "\"" + shown(token.text) + "\""));
  }
}

void read_channels(Cursor& cursor, RawJoint& joint, const Token& keyword) {
  if (!joint.channels.empty()) cursor.fail(keyword, "a second CHANNELS line for joint \"" + joint.name + "\"");
  const Token count_token = cursor.next();
  double count_value = 0.0;
  if (!Cursor::parse_double(count_token.text, count_value) || count_value != std::floor(count_value) ||
      count_value < 0 || count_value > 6) {
    cursor.fail(count_token, "expected a channel count from 0 to 6, got \"" +
                                 shown(count_token.text) + "\"");
  }
  const auto count = static_cast<std::size_t>(count_value);
  std::uint8_t seen = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Token name = cursor.peek();
    const auto channel = parse_channel(name.text);
    if (!channel) {
      if (name.text.empty() || std::find(kKeywords.begin(), kKeywords.end(), name.text) != kKeywords.end()) {
        cursor.fail(count_token, "CHANNELS declares " + std::to_string(count) + " channels but lists " +
                                     std::to_string(i));
      }
      cursor.fail(name, "unknown channel \"" + shown(name.text) + "\"" +
                            suggestion_suffix(name.text, kChannelNames));
    }
    (void)cursor.next();
    const auto bit = static_cast<std::uint8_t>(1u << static_cast<int>(*channel));
    if ((seen & bit) != 0) cursor.fail(name, "channel " + shown(name.text) + " is listed twice");
    seen |= bit;
    joint.channels.push_back(*channel);
  }
  const Token after = cursor.peek();
  if (parse_channel(after.text)) {
    cursor.fail(after, "CHANNELS declares " + std::to_string(count) +
                           " channels but lists more (\"" + shown(after.text) + "\")");
  }
}

void read_offset(Cursor& cursor, RawJoint& joint, const Token& keyword) {
  if (joint.has_offset) cursor.fail(keyword, "a second OFFSET for joint \"" + joint.name + "\"");
  for (int i = 0; i < 3; ++i) joint.offset[i] = cursor.number("an OFFSET coordinate");
  joint.has_offset = true;
}

// Reads HIERARCHY up to MOTION. Joints come out in file order (parents first).
std::vector<RawJoint> read_hierarchy(Cursor& cursor) {
  expect(cursor, "HIERARCHY", "at the start of a BVH file");
  std::vector<RawJoint> joints;
  std::vector<int> open;  // the joints whose braces are open, innermost last
  auto missing_offset = [&](const RawJoint& joint) {
    throw InputError(at_position(cursor.source(), joint.line, joint.column,
                                 (joint.end_site ? std::string("End Site of \"") +
                                                       joints[static_cast<std::size_t>(joint.parent)].name + "\""
                                                 : "joint \"" + joint.name + "\"") +
                                     " has no OFFSET"));
  };
  while (true) {
    const Token token = cursor.next();
    if (token.text.empty()) {
      if (!open.empty()) {
        const RawJoint& joint = joints[static_cast<std::size_t>(open.back())];
        const std::string what = joint.end_site
                                     ? "the End Site of \"" + joints[static_cast<std::size_t>(joint.parent)].name + "\""
                                     : "\"" + joint.name + "\"";
        cursor.fail(token, "missing \"}\" for " + what + " opened on line " + std::to_string(joint.line));
      }
      cursor.fail(token, joints.empty() ? "no ROOT in HIERARCHY" : "missing MOTION section");
    }
    const std::string_view word = token.text;
    if (word == "ROOT" || word == "JOINT") {
      if (word == "ROOT" && !open.empty()) cursor.fail(token, "ROOT inside another joint; use JOINT");
      if (word == "JOINT" && open.empty()) cursor.fail(token, "JOINT outside any ROOT");
      if (!open.empty()) {
        RawJoint& parent = joints[static_cast<std::size_t>(open.back())];
        if (parent.end_site) cursor.fail(token, "an End Site cannot have joints");
        if (!parent.has_offset) missing_offset(parent);
      }
      RawJoint joint;
      joint.line = token.line;
      joint.column = token.column;
      Token name = cursor.rest_of_line();
      std::string_view text = name.text;
      bool brace_on_line = false;
      if (text.size() >= 1 && text.back() == '{') {  // "JOINT Hips {"
        text.remove_suffix(1);
        while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
        brace_on_line = true;
      }
      if (text.empty()) cursor.fail(name, shown(word) + " needs a name");
      if (const auto bad = invalid_utf8_at(text); bad != std::string_view::npos) {
        cursor.fail({text, name.line, name.column + bad}, "the joint name is not valid UTF-8");
      }
      joint.name = std::string(text);
      joint.parent = open.empty() ? -1 : open.back();
      joints.push_back(std::move(joint));
      if (!brace_on_line) expect(cursor, "{", ("after " + shown(word) + " " + joints.back().name).c_str());
      open.push_back(static_cast<int>(joints.size()) - 1);
    } else if (word == "End") {
      const Token site = cursor.next();
      if (site.text != "Site") cursor.fail(site, "expected \"Site\" after \"End\"");
      if (open.empty()) cursor.fail(token, "End Site outside any joint");
      RawJoint& parent = joints[static_cast<std::size_t>(open.back())];
      if (parent.end_site) cursor.fail(token, "an End Site cannot have an End Site");
      if (!parent.has_offset) missing_offset(parent);
      RawJoint joint;
      joint.end_site = true;
      joint.line = token.line;
      joint.column = token.column;
      joint.parent = open.back();
      joints.push_back(std::move(joint));
      expect(cursor, "{", "after End Site");
      open.push_back(static_cast<int>(joints.size()) - 1);
    } else if (word == "OFFSET" || word == "CHANNELS") {
      if (open.empty()) cursor.fail(token, shown(word) + " outside any joint");
      RawJoint& joint = joints[static_cast<std::size_t>(open.back())];
      if (word == "OFFSET") {
        read_offset(cursor, joint, token);
      } else {
        if (joint.end_site) cursor.fail(token, "an End Site has no CHANNELS");
        read_channels(cursor, joint, token);
      }
    } else if (word == "}") {
      if (open.empty()) cursor.fail(token, "\"}\" without a matching \"{\"");
      const RawJoint& joint = joints[static_cast<std::size_t>(open.back())];
      if (!joint.has_offset) missing_offset(joint);
      open.pop_back();
    } else if (word == "MOTION") {
      if (!open.empty()) {
        const RawJoint& joint = joints[static_cast<std::size_t>(open.back())];
        cursor.fail(token, "MOTION before the \"}\" that closes \"" +
                               (joint.end_site ? std::string("End Site") : joint.name) +
                               "\" opened on line " + std::to_string(joint.line));
      }
      if (joints.empty()) cursor.fail(token, "no ROOT in HIERARCHY");
      return joints;
    } else if (cursor.at_end()) {
      // The last word of a file cut short: say so, rather than that the word is unknown.
      cursor.fail(token, "the file ends at \"" + shown(word) + "\", in the middle of the hierarchy" +
                             (open.empty() ? std::string() : " (\"" + raw_name(joints, open.back()) + "\" is not closed)"));
    } else {
      cursor.fail(token, "unknown keyword \"" + shown(word) + "\"" +
                             suggestion_suffix(word, kKeywords));
    }
  }
}

struct MotionHeader {
  double declared_frames = 0;
  std::size_t frames_line = 0;
  double frame_time = 0;
};

MotionHeader read_motion_header(Cursor& cursor) {
  MotionHeader header;
  Token frames = cursor.next();
  std::string_view count_text;
  if (frames.text.starts_with("Frames:")) {
    count_text = frames.text.substr(7);
  } else {
    cursor.fail(frames, "expected \"Frames:\" after MOTION, got \"" + shown(frames.text) + "\"");
  }
  header.frames_line = frames.line;
  Token count = frames;
  if (count_text.empty()) {
    count = cursor.next();
    count_text = count.text;
  }
  double value = 0.0;
  if (!Cursor::parse_double(count_text, value) || value < 0 || value != std::floor(value) ||
      !std::isfinite(value)) {
    cursor.fail(count, "expected a whole number of frames, got \"" + shown(count_text) + "\"");
  }
  header.declared_frames = value;
  const Token frame = cursor.next();
  if (frame.text != "Frame") cursor.fail(frame, "expected \"Frame Time:\", got \"" + shown(frame.text) + "\"");
  const Token time = cursor.next();
  std::string_view time_text;
  if (time.text.starts_with("Time:")) {
    time_text = time.text.substr(5);
  } else {
    cursor.fail(time, "expected \"Frame Time:\", got \"Frame " + shown(time.text) + "\"");
  }
  Token number = time;
  if (time_text.empty()) {
    number = cursor.next();
    time_text = number.text;
  }
  if (!Cursor::parse_double(time_text, header.frame_time) || !std::isfinite(header.frame_time)) {
    cursor.fail(number, "expected a frame time in seconds, got \"" + shown(time_text) + "\"");
  }
  if (!(header.frame_time > 0.0)) {
    cursor.fail(number, "the frame time must be greater than 0, got " + shown(time_text));
  }
  if (header.frame_time < 1.0 / kMaxFps || header.frame_time > 1.0 / kMinFps) {
    cursor.fail(number, "the frame time " + shown(time_text) +
                            " s is outside 1e-6 to 1e6 s (a frame rate no clip has)");
  }
  // The data starts on the line after "Frame Time:".
  return header;
}

// Parses motion lines straight into frames × channels values: Φ order (via column_to_dof), the
// numbers as the file writes them (degrees, the file's lengths), as many whole lines at a time as
// have been read.
class MotionParser {
 public:
  MotionParser(std::size_t first_line, std::vector<std::uint32_t> column_to_dof, double declared_frames,
               const std::string& source, ProblemList* keep_going)
      : column_to_dof_(std::move(column_to_dof)),
        keep_going_(keep_going),
        declared_frames_(declared_frames),
        source_(source),
        line_(first_line) {}

  // Parses the whole lines of [p, end), or all of it when `final`, appending one row of values per
  // motion line; returns where the unparsed rest begins.
  const char* parse(const char* p, const char* end, bool final, FrameValues& values) {
    if (column_to_dof_.empty()) return count_lines(p, end);
    return parse_rows(p, end, final, GrowingRows{values});
  }

  // The same into the `size` values from `data` on, a stretch of the frame array that another
  // thread's piece does not touch; throws StretchFull where the rows need more.
  const char* parse_into(const char* p, const char* end, bool final, double* data, std::size_t size) {
    return parse_rows(p, end, final, FixedRows{data, size});
  }

  // The values parsed so far fill values[0, parsed_values()); the rest is room for more.
  [[nodiscard]] std::size_t parsed_values() const { return used_; }
  // Parsing goes on from values[0]: the rows so far have been taken.
  void restart_values() { used_ = 0; }

  [[nodiscard]] std::size_t rows() const { return rows_; }
  [[nodiscard]] bool has_channels() const { return !column_to_dof_.empty(); }

  // A parser for a piece of the motion parsed on its own (parse_motion): from line 0, with no
  // Frames: count and no list to keep going with, so that it stops at its first error.
  [[nodiscard]] MotionParser piece() const { return MotionParser(0, column_to_dof_, INFINITY, source_, nullptr); }

  // Takes the rows a piece parser read from the whole lines that follow this parser's, as if it
  // had read them itself: rows and lines counted, their values left to the caller (a sink takes
  // the piece's vector). False, taking nothing, where the piece's rows are the first to pass the
  // Frames: count: which line that is, only parsing the piece in place can tell.
  bool absorb(const MotionParser& piece) {
    if (first_extra_line_ == 0 && static_cast<double>(rows_ + piece.rows_) > declared_frames_) return false;
    if (piece.rows_ > 0) last_row_line_ = line_ + piece.last_row_line_;
    rows_ += piece.rows_;
    line_ += piece.line_;
    return true;
  }
  // The same for a piece parsed into values[offset, ...) (parse_into): its rows are moved down to
  // follow this parser's, where blank lines left the stretches before it room to spare.
  bool absorb_at(const MotionParser& piece, FrameValues& values, std::size_t offset) {
    if (!absorb(piece)) return false;
    if (offset != used_) std::memmove(values.data() + used_, values.data() + offset, piece.used_ * sizeof(double));
    used_ += piece.used_;
    return true;
  }
  [[nodiscard]] std::size_t first_extra_line() const { return first_extra_line_; }
  // Without channels every motion line is empty, so only the lines left can prove a frame count.
  [[nodiscard]] std::size_t lines_left() const { return newlines_ + (text_after_newline_ ? 1 : 0); }

 private:
  struct GrowingRows {
    FrameValues& values;
  };
  struct FixedRows {
    double* data;
    std::size_t size;
  };

  template <class Rows>
  const char* parse_rows(const char* p, const char* end, bool final, Rows rows) {
    const char* const limit = final ? end : after_last_line_break(p, end);
    fenced_ = limit > p && (limit[-1] == '\n' || limit[-1] == '\r');
    while (p < limit) p = parse_line(p, limit, rows);
    return limit;
  }

  // Room for the next row. The array grows a block of rows at a time (up to what was reserved,
  // when that is more), not a row at a time, and shrinks to the rows parsed when the motion ends.
  // A block is at most about a megabyte, however many channels a line has.
  double* room(GrowingRows rows, std::size_t channels) const {
    FrameValues& values = rows.values;
    if (used_ + channels > values.size()) {
      const std::size_t count = std::clamp<std::size_t>(kBlockValues / channels, 1, kRowsPerBlock);
      std::size_t size = used_ + channels * count;
      if (values.capacity() >= used_ + channels) size = std::min(size, values.capacity());
      values.resize(size);
    }
    return values.data() + used_;
  }
  double* room(FixedRows rows, std::size_t channels) const {
    if (used_ + channels > rows.size) throw StretchFull{};
    return rows.data + used_;
  }

  // A CR at the very end may be the first half of a CRLF, so its line is not whole yet.
  static const char* after_last_line_break(const char* p, const char* end) {
    for (const char* q = end; q > p; --q) {
      if (q[-1] == '\n' || (q[-1] == '\r' && q != end)) return q;
    }
    return p;
  }

  const char* count_lines(const char* p, const char* end) {
    for (const char* q = p; q < end; ++q) newlines_ += *q == '\n' ? 1 : 0;
    if (p < end) text_after_newline_ = end[-1] != '\n';
    return end;
  }

  [[noreturn]] void fail(const char* line_start, const char* at, std::string message) const {
    throw InputError(at_position(source_, line_, static_cast<std::size_t>(at - line_start) + 1,
                                 std::move(message)));
  }

  template <class Rows>
  const char* parse_line(const char* p, const char* end, Rows rows) {
    const std::size_t channels = column_to_dof_.size();
    const char* const line_start = p;
    while (p < end && is_blank(*p)) ++p;
    if (p >= end || *p == '\n' || *p == '\r') {  // a blank line
      if (p < end) {
        p += (*p == '\r' && p + 1 < end && p[1] == '\n') ? 2 : 1;
        ++line_;
      }
      return p;
    }
    double* row = room(rows, channels);
    used_ += channels;
    if (const char* line_end = fenced_ ? parse_plain_line<true>(p, end, row) : parse_plain_line<false>(p, end, row)) {
      p = line_end;
    } else if (keep_going_ == nullptr) {
      p = parse_general_line(line_start, end, row);
    } else {
      try {
        p = parse_general_line(line_start, end, row);
      } catch (const InputError& error) {
        // The line counts as a frame (for the Frames: check) and the reading goes on after it,
        // its row zeros, not the numbers it had before the fault (the array is not zeroed).
        for (const Diagnostic& d : error.diagnostics()) keep_going_->add(d);
        std::fill_n(row, channels, 0.0);
        while (p < end && *p != '\n' && *p != '\r') ++p;
      }
    }
    count_row();
    if (p < end) {
      p += (*p == '\r' && p + 1 < end && p[1] == '\n') ? 2 : 1;
      ++line_;
    }
    return p;
  }

  // Any motion line, with the errors: numbers as fast_float reads them. Returns the line's end.
  const char* parse_general_line(const char* line_start, const char* end, double* row) const {
    const std::size_t channels = column_to_dof_.size();
    const char* p = line_start;
    std::size_t k = 0;
    while (true) {
      p += p < end && *p == ' ' ? 1 : 0;  // the usual one space, without a loop
      while (p < end && is_blank(*p)) ++p;
      if (p >= end || *p == '\n' || *p == '\r') break;
      const char* number_start = p;
      if (k == channels) {
        fail(line_start, p, "more numbers on this motion line than the " + std::to_string(channels) +
                                " channels need");
      }
      double value = 0.0;
      p = parse_number(line_start, number_start, end, value);
      row[column_to_dof_[k]] = value;
      ++k;
    }
    if (k != channels) {
      fail(line_start, p, "this motion line has " + std::to_string(k) + " numbers; the " +
                              std::to_string(channels) + " channels need " + std::to_string(channels));
    }
    return p;
  }

  void count_row() {
    ++rows_;
    last_row_line_ = line_;
    if (first_extra_line_ == 0 && static_cast<double>(rows_) > declared_frames_) first_extra_line_ = line_;
  }

  // The common line: exactly one number per channel, each a plain decimal ("-12.3456": a sign, at
  // most 19 digits with at least one before and after any point) whose digits fit 2^53, separated
  // by blanks. Such a number is w / 10^f with both exact doubles (f ≤ 18 < 22), so one correctly
  // rounded division gives the double nearest the decimal, the same bits as fast_float, without
  // its generality. Returns the end of the line (its line break, or `end`), or null (having
  // written some of `row`) for the general parser to read the line again, with its errors.
  //
  // The loop is written for few instructions per number, which is what bounds it: each byte's
  // digit value is computed once and also tells what follows the digits, the one space after a
  // number is taken with the number, and the sign is put into the quotient's sign bit. SIMD
  // tokenizers (token starts from bit masks of 64-byte chunks, digits joined by shuffles and
  // multiply-adds, one or two numbers per vector) measured slower than this loop: their per-number
  // bookkeeping costs as many instructions.
  template <bool kFenced>
  const char* parse_plain_line(const char* p, const char* end, double* row) const {
    // In a fenced text the last byte is a line break, which stops every scan below before `end`.
    // Past the end of an unfenced text, the digit value is that of a line break.
    const auto more = [end](const char* at) { return kFenced || at < end; };
    const auto digit_at = [more](const char* at) -> unsigned {
      return more(at) ? static_cast<unsigned>(static_cast<unsigned char>(*at)) - unsigned{'0'}
                      : static_cast<unsigned>('\n' - '0');
    };
    const auto value_of = [](char c) { return static_cast<unsigned>(c - '0'); };
    static constexpr double kPowers[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,
                                         1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18};
    const std::size_t channels = column_to_dof_.size();
    for (std::size_t k = 0; k < channels; ++k) {
      unsigned digit = digit_at(p);
      while (digit == value_of(' ') || digit == value_of('\t')) digit = digit_at(++p);
      const bool negative = digit == value_of('-');
      if (negative) digit = digit_at(++p);
      const char* const digits = p;
      std::uint64_t w = 0;
      while (digit <= 9) {
        w = w * 10 + digit;
        digit = digit_at(++p);
      }
      std::size_t digit_count = static_cast<std::size_t>(p - digits);
      if (digit_count == 0) return nullptr;
      std::size_t fraction = 0;
      if (digit == value_of('.')) {
        const char* const point = ++p;
        digit = digit_at(p);
        while (digit <= 9) {
          w = w * 10 + digit;
          digit = digit_at(++p);
        }
        fraction = static_cast<std::size_t>(p - point);
        if (fraction == 0) return nullptr;
        digit_count += fraction;
      }
      if (digit_count > 19 || w > (std::uint64_t{1} << 53)) return nullptr;
      const double magnitude = static_cast<double>(static_cast<std::int64_t>(w)) / kPowers[fraction];
      const auto sign = static_cast<std::uint64_t>(negative) << 63;
      row[column_to_dof_[k]] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(magnitude) ^ sign);
      if (digit == value_of(' ')) {
        ++p;
      } else if (digit != value_of('\t') && digit != value_of('\r') && digit != value_of('\n')) {
        return nullptr;
      }
    }
    while (more(p) && (*p == ' ' || *p == '\t')) ++p;
    return !more(p) || *p == '\n' || *p == '\r' ? p : nullptr;
  }

  // Any number fast_float reads (exponents, many digits, a leading '+'), with the errors. (An
  // eight-bytes-at-a-time digit parser was tried for the plain path and measured slower than the
  // byte loop there: it chains each number's position on the one before.)
  const char* parse_number(const char* line_start, const char* start, const char* end,
                                   double& value) const {
    const char* q = start;
    if (*q == '+' && q + 1 < end && q[1] != '-' && q[1] != '+') ++q;
    const auto result = fast_float::from_chars(q, end, value);
    const char* p = result.ptr;
    if (result.ec != std::errc() || (p < end && !is_space(*p))) {
      const char* token_end = start;
      while (token_end < end && !is_space(*token_end)) ++token_end;
      fail(line_start, start,
           "expected a number, got \"" +
               shown(std::string_view(start, static_cast<std::size_t>(token_end - start))) + "\"");
    }
    if (!std::isfinite(value)) {
      fail(line_start, start,
           "\"" + shown(std::string_view(start, static_cast<std::size_t>(p - start))) +
               "\" is not a finite number");
    }
    return p;
  }

  static constexpr std::size_t kRowsPerBlock = 1024;
  static constexpr std::size_t kBlockValues = std::size_t{1} << 17;
  std::vector<std::uint32_t> column_to_dof_;
  ProblemList* keep_going_;
  bool fenced_ = false;  // the text being parsed ends with a line break
  std::size_t used_ = 0;  // values.size() up to here are parsed rows
  double declared_frames_;
  const std::string& source_;
  std::size_t line_;
  std::size_t rows_ = 0;
  std::size_t last_row_line_ = 0;
  std::size_t first_extra_line_ = 0;
  std::size_t newlines_ = 0;
  bool text_after_newline_ = false;
};

// The pieces of the motion that threads parse: about the text at hand over the threads, within
// these bounds.
constexpr std::size_t kPieceBytes = std::size_t{1} << 20;
constexpr std::size_t kSmallestPiece = std::size_t{1} << 16;

// Without a sink, a step holds several pieces a thread, which the threads take as each finishes
// one: a thread that the machine slows down then parses fewer, rather than the others waiting for
// it at every step.
constexpr std::size_t kPiecesPerThread = 4;

struct PieceSizes {
  std::size_t smallest = kSmallestPiece, largest = kPieceBytes;
};

// The rows parsed into `values` so far, to the sink (if any), which may keep the vector.
void deliver(MotionParser& parser, FrameValues& values, BvhFrameSink* sink, std::size_t channels) {
  if (sink == nullptr || parser.parsed_values() == 0) return;
  sink->take_frames(values, parser.parsed_values(), parser.parsed_values() / channels);
  parser.restart_values();
}

// What parse_motion keeps from one call to the next: the pieces' vectors keep their capacity, so
// a long text's pieces are parsed into memory faulted in once.
struct PieceWork {
  std::vector<std::string_view> pieces;
  std::vector<MotionParser> parsers;
  std::vector<FrameValues> values;
  std::vector<std::size_t> offsets;
  std::vector<std::uint8_t> failed;
  const char* end = nullptr;  // of the text
  bool final = false;         // the text is the whole rest of the file

  [[nodiscard]] const char* end_of(std::size_t i) const { return pieces[i].data() + pieces[i].size(); }
  // Only the piece that ends the text may end without a line break.
  [[nodiscard]] bool last(std::size_t i) const { return final && end_of(i) == end; }
  void start(const MotionParser& parser) {
    parsers.clear();
    for (std::size_t i = 0; i < pieces.size(); ++i) parsers.push_back(parser.piece());
    failed.assign(pieces.size(), 0);
  }
};

// A step without a sink: the pieces parsed straight into their stretches of the frame array, one
// row a line feed, so that no thread copies another's rows. A piece that fails, or whose rows are
// the first to pass the Frames: count, is parsed again in place and ends the step (it may take
// room the pieces after it used). Returns where the step ends.
const char* parse_pieces_in_place(MotionParser& parser, FrameValues& values, unsigned threads,
                                  std::size_t channels, PieceWork& work) {
  const std::size_t count = work.pieces.size();
  auto& offsets = work.offsets;
  offsets.resize(count + 1);
  parallel_for(count, threads, [&](std::size_t i) {
    const std::string_view piece = work.pieces[i];
    offsets[i + 1] = (count_line_feeds(piece) + (piece.back() != '\n' ? 1 : 0)) * channels;
  });
  offsets[0] = parser.parsed_values();
  for (std::size_t i = 0; i < count; ++i) offsets[i + 1] += offsets[i];
  if (values.size() < offsets[count]) values.resize(offsets[count]);
  work.start(parser);
  parallel_for(count, threads, [&](std::size_t i) {
    try {
      (void)work.parsers[i].parse_into(work.pieces[i].data(), work.end_of(i), work.last(i), values.data() + offsets[i],
                                       offsets[i + 1] - offsets[i]);
    } catch (const InputError&) {
      work.failed[i] = 1;
    } catch (const StretchFull&) {
      work.failed[i] = 1;
    }
  });
  for (std::size_t i = 0; i < count; ++i) {
    if (work.failed[i] != 0 || !parser.absorb_at(work.parsers[i], values, offsets[i])) {
      (void)parser.parse(work.pieces[i].data(), work.end_of(i), work.last(i), values);
      return work.end_of(i);
    }
  }
  return work.end_of(count - 1);
}

// A step with a sink: each piece parsed into a vector of its own, which the sink takes.
const char* parse_pieces_for_sink(MotionParser& parser, FrameValues& values, unsigned threads,
                                  BvhFrameSink* sink, std::size_t channels, PieceWork& work) {
  const std::size_t count = work.pieces.size();
  work.values.resize(std::max(work.values.size(), count));
  work.start(parser);
  parallel_for(count, threads, [&](std::size_t i) {
    work.values[i].clear();
    try {
      (void)work.parsers[i].parse(work.pieces[i].data(), work.end_of(i), work.last(i), work.values[i]);
    } catch (const InputError&) {
      work.failed[i] = 1;
    }
  });
  for (std::size_t i = 0; i < count; ++i) {
    if (work.failed[i] != 0 || !parser.absorb(work.parsers[i])) {
      (void)parser.parse(work.pieces[i].data(), work.end_of(i), work.last(i), values);
      deliver(parser, values, sink, channels);
    } else {
      deliver(work.parsers[i], work.values[i], sink, channels);
    }
  }
  return work.end_of(count - 1);
}

// Parses [p, end) as parser.parse does, on up to `threads` threads (a sink may ask for fewer, step
// by step): the whole lines a step at a time, each step split at line feeds into pieces (of
// `sizes`: one a thread with a sink, kPiecesPerThread without), each piece parsed on its own,
// then taken in order. A piece whose parse fails, or
// whose rows are the first to pass the Frames: count, is parsed again in place, so that errors
// (and the problems a keep-going read lists) carry the lines, and come in the order, that the
// serial reader gives: the values and the errors are the same for any number of threads. Text
// after the last line feed waits for more (or, at the end, goes to the last piece); text without
// line feeds (CR line breaks only, or one long line) is parsed serially.
const char* parse_motion(MotionParser& parser, const char* p, const char* end, bool final, FrameValues& values,
                         unsigned threads, PieceSizes sizes, BvhFrameSink* sink, std::size_t channels, PieceWork& work) {
  const auto size = static_cast<std::size_t>(end - p);
  const void* last_feed = size == 0 ? nullptr : memrchr(p, '\n', size);
  if (threads <= 1 || !parser.has_channels() || size < 2 * sizes.smallest || last_feed == nullptr) {
    const char* rest = parser.parse(p, end, final, values);
    deliver(parser, values, sink, channels);
    return rest;
  }
  const char* const limit = final ? end : static_cast<const char*>(last_feed) + 1;
  work.end = end;
  work.final = final;
  while (p < limit) {
    const unsigned now = sink != nullptr ? std::clamp(sink->parse_threads(threads), 1u, threads) : threads;
    const std::size_t most = sink != nullptr ? now : now * kPiecesPerThread;
    const auto left = static_cast<std::size_t>(limit - p);
    const std::size_t piece = std::clamp<std::size_t>(left / most + 1, sizes.smallest, sizes.largest);
    cut_at_line_feeds({p, left}, piece, most, work.pieces);
    if (work.pieces.size() == 1) {
      (void)parser.parse(p, work.end_of(0), work.last(0), values);
      deliver(parser, values, sink, channels);
      p = work.end_of(0);
    } else if (sink == nullptr) {
      p = parse_pieces_in_place(parser, values, threads, channels, work);
    } else {
      p = parse_pieces_for_sink(parser, values, threads, sink, channels, work);
    }
  }
  return limit;
}

std::string unique_end_name(const std::string& parent, std::set<std::string>& taken) {
  std::string name = parent + "_end";
  for (int n = 2; taken.contains(name); ++n) name = parent + "_end" + std::to_string(n);
  taken.insert(name);
  return name;
}

// The hierarchy and the MOTION header, up to the first motion line.
struct BvhHeader {
  std::vector<RawJoint> joints;
  MotionHeader motion;
  std::size_t motion_start = 0;  // offset of the first motion line in the text
  std::size_t motion_line = 0;   // its line number
};

BvhHeader read_header(std::string_view text, bool complete, const std::string& source) {
  Cursor cursor(text, source, complete);
  BvhHeader header;
  header.joints = read_hierarchy(cursor);
  header.motion = read_motion_header(cursor);
  // The motion starts on the line after "Frame Time:"; nothing else may follow the time.
  std::size_t pos = cursor.position();
  std::size_t line = cursor.line();
  while (pos < text.size() && text[pos] != '\n' && text[pos] != '\r') {
    if (!is_blank(text[pos])) {
      throw InputError(at_position(source, line, cursor.column() + (pos - cursor.position()),
                                   "unexpected text after the frame time"));
    }
    ++pos;
  }
  // The line break must be whole: a CR may be the first half of a CRLF.
  if (!complete && pos + 1 >= text.size()) throw NeedMoreText{};
  if (pos < text.size()) {
    pos += (text[pos] == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ? 2 : 1;
    ++line;
  }
  header.motion_start = pos;
  header.motion_line = line;
  return header;
}

// The joints of the hierarchy as a posec skeleton, and the Φ index of each motion column.
struct BvhLayout {
  std::vector<std::uint32_t> column_to_dof;
  std::size_t channel_count = 0;
};

BvhLayout build_document(const std::vector<RawJoint>& raw, const std::string& source,
                         const BvhReadOptions& options, BvhDocument& document) {
  // Joints, end sites and their names. Real joints keep their names; an End Site takes
  // <parent>_end, or _end2, _end3, … when that is taken.
  std::set<std::string> taken;
  for (const RawJoint& joint : raw) {
    if (joint.end_site) continue;
    if (!taken.insert(joint.name).second) {
      throw InputError(at_position(source, joint.line, joint.column,
                                   "duplicate joint name \"" + joint.name + "\""));
    }
  }
  // An End Site at OFFSET 0 0 0 that is the only child of a joint without channels marks that joint
  // as a leaf (posec writes one under each fixed leaf, as many readers want an End Site there) and
  // adds no point of its own: it is not kept.
  std::vector<std::size_t> children(raw.size(), 0);
  for (const RawJoint& joint : raw) {
    if (joint.parent >= 0) ++children[static_cast<std::size_t>(joint.parent)];
  }
  auto leaf_marker = [&](const RawJoint& joint) {
    if (!joint.end_site || joint.offset != glm::dvec3(0.0)) return false;
    const auto parent = static_cast<std::size_t>(joint.parent);
    return raw[parent].channels.empty() && children[parent] == 1 && !raw[parent].end_site;
  };
  std::vector<JointSpec> specs;
  std::vector<int> spec_of_raw(raw.size(), -1);
  std::vector<std::uint32_t> column_to_dof;  // file column → Φ index
  std::map<std::string, int> order_votes;
  std::size_t channel_count = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const RawJoint& joint = raw[i];
    if (joint.end_site && (!options.end_sites || leaf_marker(joint))) continue;
    JointSpec spec;
    spec.name = joint.end_site ? unique_end_name(raw[static_cast<std::size_t>(joint.parent)].name, taken)
                               : joint.name;
    if (joint.parent >= 0) spec.parent = specs[static_cast<std::size_t>(spec_of_raw[static_cast<std::size_t>(joint.parent)])].name;
    spec.offset = joint.offset;
    // Position channels are the joint's translation, so they come first in the product; rotations
    // multiply in the listed order. Φ follows the product's order.
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      if (joint.channels[k] <= BvhChannel::Zposition) order.push_back(k);
    }
    std::string rotation_letters;
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      if (joint.channels[k] >= BvhChannel::Xrotation) {
        order.push_back(k);
        rotation_letters += static_cast<char>('x' + (static_cast<int>(joint.channels[k]) - 3));
      }
    }
    if (rotation_letters.size() == 3) ++order_votes[rotation_letters];
    std::vector<std::uint32_t> local_dof(joint.channels.size());
    for (std::size_t d = 0; d < order.size(); ++d) {
      const std::size_t k = order[d];
      const int c = static_cast<int>(joint.channels[k]);
      const bool position = c < 3;
      const int axis = position ? c : c - 3;
      ChannelSpec channel;
      channel.op = position ? ChannelOp::Translate : ChannelOp::Rotate;
      channel.axis = Axis::coordinate(axis);
      channel.name = std::string(1, position ? 't' : 'r') + static_cast<char>('x' + axis);
      spec.channels.push_back(channel);
      if (position && options.position == BvhPositionMode::Replace) {
        spec.rest[channel.name] = joint.offset[axis];
        spec.offset[axis] = 0.0;
      }
      local_dof[k] = static_cast<std::uint32_t>(d);
    }
    spec.type = spec.channels.empty() ? JointType::Fixed : JointType::Custom;
    if (!std::is_sorted(local_dof.begin(), local_dof.end())) spec.file_columns = local_dof;
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      column_to_dof.push_back(static_cast<std::uint32_t>(channel_count) + local_dof[k]);
    }
    channel_count += joint.channels.size();
    spec_of_raw[i] = static_cast<int>(specs.size());
    specs.push_back(std::move(spec));
  }

  SkeletonDescription description;
  description.length_unit = options.units;
  description.angle_unit = AngleUnit::Degree;
  description.joints = std::move(specs);
  {
    std::string name = source;
    const auto slash = name.find_last_of('/');
    if (slash != std::string::npos) name = name.substr(slash + 1);
    const auto dot = name.find_last_of('.');
    description.name = dot == std::string::npos ? name : name.substr(0, dot);
  }
  const auto problems = build_skeleton(std::move(description), document.skeleton);
  if (!problems.empty()) {
    // Names are the only thing a BVH file can get wrong here (e.g. a joint named like an end site).
    std::size_t raw_index = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (spec_of_raw[i] == static_cast<int>(problems.front().joint)) raw_index = i;
    }
    throw InputError(at_position(source, raw[raw_index].line, raw[raw_index].column,
                                 problems.front().message));
  }
  int best_votes = 0;
  for (const auto& [order, votes] : order_votes) {
    if (votes > best_votes) {
      best_votes = votes;
      document.euler_order = order;
    }
  }

  return {std::move(column_to_dof), channel_count};
}

BvhDocument read_bvh_text(TextWindow& text, const std::string& source, const BvhReadOptions& options,
                          const Warnings& warnings, BvhFrameSink* sink) {
  BvhHeader header;
  while (true) {
    try {
      header = read_header(text.view(), text.complete(), source);
      break;
    } catch (const NeedMoreText&) {
      text.read_arrived();
    }
  }
  BvhDocument document;
  const auto [column_to_dof, channel_count] = build_document(header.joints, source, options, document);
  document.declared_frames = header.motion.declared_frames;
  Clip& clip = document.clip;
  clip.rate = FrameRate::period(header.motion.frame_time);
  clip.dof_count = channel_count;
  if (sink != nullptr) sink->begin(document);

  MotionParser parser(header.motion_line, column_to_dof, header.motion.declared_frames, source, options.keep_going);
  const unsigned threads = resolve_threads(options.threads);
  const PieceSizes pieces = options.piece_bytes == 0 ? PieceSizes{} : PieceSizes{options.piece_bytes, options.piece_bytes};
  PieceWork work;
  text.consume(header.motion_start);
  if (sink == nullptr && channel_count > 0) {
    // Reserve what the data can hold at most (two bytes per number), never what the header claims.
    if (const auto bytes = text.remaining()) {
      const double provable = static_cast<double>(*bytes / (2 * channel_count) + 1);
      clip.values.reserve(static_cast<std::size_t>(std::min(header.motion.declared_frames, provable)) *
                          channel_count);
      advise_huge_pages(clip.values.data(), clip.values.capacity() * sizeof(double));
    }
  }
  while (true) {
    const std::string_view view = text.view();
    const char* rest = parse_motion(parser, view.data(), view.data() + view.size(), text.complete(), clip.values,
                                    threads, pieces, sink, channel_count, work);
    if (text.complete()) break;
    text.consume(static_cast<std::size_t>(rest - view.data()));
    // A sink is given the motion a window of the largest piece at a time, split over the threads,
    // so that parsing on more threads holds no more text and no more rows than on one; from a pipe,
    // what has arrived of it.
    text.read_arrived(sink != nullptr ? pieces.largest : threads * pieces.largest);
  }

  const std::size_t rows =
      channel_count == 0
          ? static_cast<std::size_t>(std::min(header.motion.declared_frames, static_cast<double>(parser.lines_left())))
          : parser.rows();
  if (static_cast<double>(rows) != header.motion.declared_frames) {
    const std::string message = "\"Frames: " + format_number(header.motion.declared_frames) +
                                "\" but the file has " + std::to_string(rows) + " motion line" +
                                (rows == 1 ? "" : "s");
    if (!options.trust_frame_data) {
      const std::size_t at = parser.first_extra_line() != 0 ? parser.first_extra_line() : header.motion.frames_line;
      const Diagnostic error = at_position(source, at, 1, message + " (" + option_ref("trust_frame_data") + " takes the lines as they are)");
      if (options.keep_going == nullptr) throw InputError(error);
      options.keep_going->add(error);
    } else {
      warnings(source + ":" + std::to_string(header.motion.frames_line) + ": " + message + "; using the " +
               std::to_string(rows) + " lines present");
    }
  }
  // Frames that are not motion lines: the rest pose for a clip of none (posec needs a pose), and
  // empty frames for a skeleton without channels.
  std::vector<double> extra;
  std::size_t extra_frames = 0;
  if (rows == 0 && channel_count != 0) {
    warnings(source + ": no motion frames; using the rest pose");
    extra = document.skeleton.rest_pose();
    extra_frames = 1;
  } else if (channel_count == 0) {
    extra_frames = std::max<std::size_t>(rows, 1);
  }
  if (sink != nullptr) {
    clip.values = {};
    if (extra_frames > 0) sink->frames(extra, extra_frames);
  } else {
    clip.values.resize(parser.parsed_values());
    clip.frames = parser.rows();
    for (std::size_t f = 0; f < extra_frames; ++f) clip.append_frame(extra);
  }
  return document;
}

}  // namespace

BvhDocument read_bvh(std::string_view text, const std::string& source, const BvhReadOptions& options,
                     const Warnings& warnings) {
  TextWindow whole(text);
  return read_bvh_text(whole, source, options, warnings, nullptr);
}

BvhDocument read_bvh(InputStream& input, std::string head, const BvhReadOptions& options,
                     const Warnings& warnings, BvhFrameSink* sink) {
  TextWindow streamed(input, std::move(head));
  return read_bvh_text(streamed, input.display_name(), options, warnings, sink);
}

}  // namespace posec
