// IK targets from a world CSV (positions or matrices) as posec writes it.
#include <fast_float/fast_float.h>

#include <cmath>
#include <map>

#include <glm/gtc/quaternion.hpp>

#include "posec/base/number_format.hpp"
#include "posec/formats/ik_targets.hpp"

namespace posec {

namespace {

constexpr std::string_view kMatrixHeader =
    "frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,m33";
constexpr std::string_view kPositionHeader = "frame,time,joint,x,y,z";

struct Field {
  std::string text;
  std::size_t column = 1;  // 1-based, where the field starts
};

// Fields of one line; a quoted field (a joint name) may hold commas and doubled quotes.
bool split(std::string_view line, std::vector<Field>& fields) {
  fields.clear();
  fields.push_back({});
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back().text += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back().text += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back({{}, i + 2});
    } else {
      fields.back().text += c;
    }
  }
  return !quoted;
}

double determinant(const Affine& m) {
  return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
         m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

// One row, as read.
struct Row {
  std::size_t line = 0;
  std::size_t frame = 0;
  double time = 0.0;
  std::size_t effector = 0;
  IkGoal goal;
};

class CsvTargetReader {
 public:
  CsvTargetReader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  IkTargets read() {
    IkTargets targets;
    targets.source = source_;
    std::string_view line;
    if (!next_line(line)) throw InputError(in_file(source_, "empty target file: expected a header " + std::string(kPositionHeader)));
    if (line == kMatrixHeader) {
      matrices_ = true;
    } else if (line != kPositionHeader) {
      throw InputError(at_position(source_, line_, 1,
                                   "not a world CSV header: expected " + std::string(kPositionHeader) + " or the matrices form " +
                                       std::string(kMatrixHeader) + ", as `posec compile --csv` writes"));
    }
    std::vector<Row> rows;
    std::map<std::string, std::size_t, std::less<>> index;
    while (next_line(line)) {
      if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
      rows.push_back(read_row(line, index, targets));
    }
    if (rows.empty()) throw InputError(in_file(source_, "no targets: the file has a header and no rows"));
    assemble(rows, targets);
    return targets;
  }

 private:
  bool next_line(std::string_view& line) {
    if (position_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', position_);
    line = text_.substr(position_, end == std::string_view::npos ? std::string_view::npos : end - position_);
    position_ = end == std::string_view::npos ? text_.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_;
    return true;
  }

  double number(const Field& field, const char* what) const {
    double value = 0.0;
    const char* begin = field.text.data();
    const char* end = begin + field.text.size();
    const auto result = fast_float::from_chars(begin, end, value);
    if (field.text.empty() || result.ec != std::errc() || result.ptr != end) {
      throw InputError(at_position(source_, line_, field.column, std::string(what) + " \"" + field.text + "\" is not a number"));
    }
    if (!std::isfinite(value)) {
      throw InputError(at_position(source_, line_, field.column, std::string(what) + " is " + field.text + ": targets must be finite"));
    }
    return value;
  }

  Row read_row(std::string_view line, std::map<std::string, std::size_t, std::less<>>& index, IkTargets& targets) {
    const std::size_t expected = matrices_ ? 19 : 6;
    if (!split(line, fields_)) throw InputError(at_position(source_, line_, line.size(), "unterminated quoted field"));
    if (fields_.size() != expected) {
      throw InputError(at_position(source_, line_, 1, std::to_string(fields_.size()) + " fields where the header has " + std::to_string(expected)));
    }
    Row row;
    row.line = line_;
    const double frame = number(fields_[0], "frame");
    if (frame < 0.0 || frame != std::floor(frame) || frame > 1e12) {
      throw InputError(at_position(source_, line_, 1, "frame " + fields_[0].text + " is not a whole number ≥ 0"));
    }
    row.frame = static_cast<std::size_t>(frame);
    row.time = number(fields_[1], "time");
    const std::string& joint = fields_[2].text;
    auto [it, added] = index.try_emplace(joint, targets.effectors.size());
    if (added) {
      IkTargetEffector effector;
      effector.joint = joint;
      effector.settings.position = true;
      effector.settings.orientation = matrices_;
      effector.where = source_ + ":" + std::to_string(line_);
      targets.effectors.push_back(std::move(effector));
    }
    row.effector = it->second;
    if (!matrices_) {
      for (int i = 0; i < 3; ++i) row.goal.position[i] = number(fields_[3 + static_cast<std::size_t>(i)], "coordinate");
      return row;
    }
    double m[16];
    for (int i = 0; i < 16; ++i) m[i] = number(fields_[3 + static_cast<std::size_t>(i)], "matrix entry");
    row.goal.position = {m[3], m[7], m[11]};
    Affine world;
    for (int i = 0; i < 12; ++i) world.m[i] = m[i];
    if (!(std::abs(determinant(world)) > 0.0)) {
      throw InputError(at_position(source_, line_, fields_[3].column, "the matrix is singular: no orientation to reach"));
    }
    // As the solver sees the joint's frame: a frame that scales or shears by its nearest rotation.
    row.goal.orientation = glm::normalize(frame_rotation(world));
    return row;
  }

  // Rows into frames: a frame's rows together and frames in order, counted from the first; the
  // rate from the times, which must all be of one.
  void assemble(const std::vector<Row>& rows, IkTargets& targets) const {
    const std::size_t first = rows.front().frame;
    const std::size_t effectors = targets.effectors.size();
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i].frame < rows[i - 1].frame) {
        throw InputError(at_position(source_, rows[i].line, 1, "frame " + std::to_string(rows[i].frame) + " after frame " +
                                                                   std::to_string(rows[i - 1].frame) + ": rows must be in frame order"));
      }
    }
    targets.frames = rows.back().frame - first + 1;
    if (targets.frames > rows.size() * 1000 + 1000) {
      throw InputError(at_position(source_, rows.back().line, 1, "frame " + std::to_string(rows.back().frame) +
                                                                     " leaves most frames without targets: frames must be numbered consecutively"));
    }
    IkGoal inactive;
    inactive.active = false;
    targets.goals.assign(targets.frames * effectors, inactive);
    targets.lines.assign(targets.frames, 0);
    for (const Row& row : rows) {
      const std::size_t f = row.frame - first;
      IkGoal& goal = targets.goals[f * effectors + row.effector];
      if (goal.active) {
        throw InputError(at_position(source_, row.line, 1, "joint \"" + targets.effectors[row.effector].joint +
                                                               "\" has a second target in frame " + std::to_string(row.frame)));
      }
      goal = row.goal;
      if (targets.lines[f] == 0) targets.lines[f] = row.line;
    }
    for (std::size_t f = 0; f < targets.frames; ++f) targets.frames_without_targets += targets.lines[f] == 0 ? 1 : 0;
    targets.rate = rate_of(rows, first);
  }

  // The rate the times are of: a writer's frame / fps or frame · period exactly, else the spacing
  // when every time is within 1e-6 of a frame of it. One frame tells none.
  std::optional<FrameRate> rate_of(const std::vector<Row>& rows, std::size_t first) const {
    const Row* far = &rows.front();
    for (const Row& row : rows) {
      if (row.frame != first) far = &row;
    }
    if (far->frame == first) return std::nullopt;
    const double t0 = rows.front().time;
    const double spacing = (far->time - t0) / static_cast<double>(far->frame - first);
    if (!(spacing > 0.0)) {
      throw InputError(at_position(source_, far->line, 1, "time " + format_number(far->time) + " of frame " +
                                                                                 std::to_string(far->frame) + " does not come after the first frame's"));
    }
    const double whole = std::max(1.0, std::round(1.0 / spacing));
    const FrameRate candidates[] = {FrameRate::per_second(whole), FrameRate::period(spacing), FrameRate::per_second(1.0 / spacing)};
    for (const FrameRate& rate : candidates) {
      bool fits = true;
      for (const Row& row : rows) {
        const double expected = t0 + rate.time(row.frame - first);
        if (std::abs(row.time - expected) > 1e-6 * rate.seconds_per_frame()) {
          fits = false;
          break;
        }
      }
      if (fits) return rate;
    }
    // Not one rate: the first row off the spacing its first two frames give.
    const Row* second = nullptr;
    for (const Row& row : rows) {
      if (row.frame != first) {
        second = &row;
        break;
      }
    }
    const double step = (second->time - t0) / static_cast<double>(second->frame - first);
    for (const Row& row : rows) {
      const double expected = t0 + step * static_cast<double>(row.frame - first);
      if (std::abs(row.time - expected) > 1e-6 * std::abs(step)) {
        throw InputError(at_position(source_, row.line, 1,
                                     "time " + format_number(row.time) + " of frame " + std::to_string(row.frame) + " is not " +
                                         format_number(expected) + ": a target file's times must be of one frame rate"));
      }
    }
    return FrameRate::period(spacing);
  }


  std::string_view text_;
  const std::string& source_;
  std::size_t position_ = 0;
  std::size_t line_ = 0;
  bool matrices_ = false;
  std::vector<Field> fields_;
};

}  // namespace

IkTargets read_ik_targets_csv(std::string_view text, const std::string& source) {
  return CsvTargetReader(text, source).read();
}

Diagnostic IkTargets::locate(std::size_t frame, std::string message) const {
  if (frame < lines.size() && lines[frame] != 0) return at_position(source, lines[frame], 1, std::move(message));
  return in_file(source, std::move(message));
}

IkTargets read_ik_targets(std::string_view text, const std::string& source) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start != std::string_view::npos && text[start] == '{') return read_ik_targets_json(text, source);
  return read_ik_targets_csv(text, source);
}

}  // namespace posec
