// IK targets from a world CSV (positions or matrices) as posec writes it, parsed as they are
// pulled: a clip's targets are never all in memory.
#include <fast_float/fast_float.h>

#include <cmath>
#include <deque>
#include <map>

#include <glm/gtc/quaternion.hpp>

#include "posec/base/number_format.hpp"
#include "formats/text_window.hpp"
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

// Frames that have no row in a stretch longer than this are taken for a numbering error, not a
// clip with a gap (which would otherwise produce that many empty frames).
constexpr std::size_t kLongestGap = 100000;

class CsvTargetStream final : public IkTargetSource {
 public:
  CsvTargetStream(TextWindow window, std::string source) : window_(std::move(window)), source_(std::move(source)) {
    std::string_view line;
    if (!next_line(line)) throw InputError(in_file(source_, "empty target file: expected a header " + std::string(kPositionHeader)));
    if (line == kMatrixHeader) {
      matrices_ = true;
    } else if (line != kPositionHeader) {
      throw InputError(at_position(source_, line_, 1,
                                   "not a world CSV header: expected " + std::string(kPositionHeader) + " or the matrices form " +
                                       std::string(kMatrixHeader) + ", as `posec compile --csv` writes"));
    }
    // The first frame's rows name the effectors; the next frame's first row gives the rate.
    Row row;
    if (!read_row(row, true)) throw InputError(in_file(source_, "no targets: the file has a header and no rows"));
    first_frame_ = row.frame;
    t0_ = row.time;
    queue_.push_back(row);
    while (read_row(row, true)) {
      queue_.push_back(row);
      if (row.frame != first_frame_) break;
    }
    if (queue_.back().frame != first_frame_) {
      const Row& second = queue_.back();
      const double spacing = (second.time - t0_) / static_cast<double>(second.frame - first_frame_);
      if (!(spacing > 0.0)) {
        throw InputError(at_position(source_, second.line, 1, "time " + format_number(second.time) + " of frame " +
                                                                  std::to_string(second.frame) + " does not come after the first frame's"));
      }
      // A whole fps as a writer's frame / fps, else the period as its frame · period.
      const double fps = 1.0 / spacing;
      rate_ = std::abs(fps - std::round(fps)) <= 1e-9 * fps ? FrameRate::per_second(std::round(fps)) : FrameRate::period(spacing);
      rate_line_ = second.line;
    }
    for (const Row& queued : queue_) check_time(queued);
  }

  [[nodiscard]] const std::string& source() const override { return source_; }
  [[nodiscard]] const std::vector<IkTargetEffector>& effectors() const override { return effectors_; }
  [[nodiscard]] std::optional<FrameRate> rate() const override { return rate_; }
  [[nodiscard]] std::size_t rate_line() const override { return rate_line_; }
  [[nodiscard]] std::optional<std::size_t> frame_count() const override { return std::nullopt; }

  std::size_t next(std::size_t max, std::vector<IkGoal>& goals, std::vector<std::size_t>& lines) override {
    const std::size_t n = effectors_.size();
    IkGoal inactive;
    inactive.active = false;
    goals.assign(max * n, inactive);
    lines.assign(max, 0);
    std::size_t count = 0;
    Row row;
    while (count < max && peek(row)) {
      const std::size_t frame = first_frame_ + produced_;
      if (row.frame > frame + kLongestGap) {
        throw InputError(at_position(source_, row.line, 1, "frame " + std::to_string(row.frame) + " after frame " + std::to_string(frame - 1) +
                                                               " leaves more than " + std::to_string(kLongestGap) +
                                                               " frames without targets: frames must be numbered consecutively"));
      }
      // A frame without rows keeps its goals inactive.
      while (row.frame == frame) {
        IkGoal& goal = goals[count * n + row.effector];
        if (goal.active) {
          throw InputError(at_position(source_, row.line, 1, "joint \"" + effectors_[row.effector].joint +
                                                                 "\" has a second target in frame " + std::to_string(row.frame)));
        }
        goal = row.goal;
        if (lines[count] == 0) lines[count] = row.line;
        pop();
        if (!peek(row)) break;
      }
      ++count;
      ++produced_;
    }
    goals.resize(count * n);
    lines.resize(count);
    return count;
  }

 private:
  // The next row without taking it; false at the end.
  bool peek(Row& row) {
    if (queue_.empty()) {
      Row next;
      if (!read_row(next, false)) return false;
      check_time(next);
      queue_.push_back(next);
    }
    row = queue_.front();
    return true;
  }
  void pop() { queue_.pop_front(); }

  // Lines from the window, consumed a batch at a time (a consume per line would copy the rest).
  bool next_line(std::string_view& line) {
    while (true) {
      const std::string_view view = window_.view();
      const std::size_t end = view.find('\n', cursor_);
      if (end != std::string_view::npos || (window_.complete() && cursor_ < view.size())) {
        const std::size_t stop = end == std::string_view::npos ? view.size() : end;
        line = view.substr(cursor_, stop - cursor_);
        cursor_ = end == std::string_view::npos ? view.size() : end + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        ++line_;
        return true;
      }
      if (window_.complete()) return false;
      window_.consume(cursor_);
      cursor_ = 0;
      window_.read_more();
    }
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

  // The next row (blank lines skipped); false at the end. In the first frame a new joint is a new
  // effector; later it is an error, since the effectors were fixed by then.
  bool read_row(Row& row, bool first_frame) {
    std::string_view line;
    do {
      if (!next_line(line)) return false;
    } while (line.find_first_not_of(" \t") == std::string_view::npos);
    const std::size_t expected = matrices_ ? 19 : 6;
    if (!split(line, fields_)) throw InputError(at_position(source_, line_, line.size(), "unterminated quoted field"));
    if (fields_.size() != expected) {
      throw InputError(at_position(source_, line_, 1, std::to_string(fields_.size()) + " fields where the header has " + std::to_string(expected)));
    }
    row.line = line_;
    const double frame = number(fields_[0], "frame");
    if (frame < 0.0 || frame != std::floor(frame) || frame > 1e12) {
      throw InputError(at_position(source_, line_, 1, "frame " + fields_[0].text + " is not a whole number ≥ 0"));
    }
    row.frame = static_cast<std::size_t>(frame);
    if (row.frame < last_frame_) {
      throw InputError(at_position(source_, line_, 1, "frame " + std::to_string(row.frame) + " after frame " +
                                                          std::to_string(last_frame_) + ": rows must be in frame order"));
    }
    last_frame_ = row.frame;
    row.time = number(fields_[1], "time");
    row.effector = effector_of(fields_[2].text, first_frame && (queue_.empty() || row.frame == queue_.front().frame));
    read_goal(row);
    return true;
  }

  std::size_t effector_of(const std::string& joint, bool may_add) {
    if (const auto it = index_.find(joint); it != index_.end()) return it->second;
    if (!may_add) {
      throw InputError(at_position(source_, line_, fields_[2].column, "joint \"" + joint + "\" has no target in the first frame (" +
                                                                          std::to_string(first_frame_) +
                                                                          "): every effector must have a row there"));
    }
    index_.emplace(joint, effectors_.size());
    IkTargetEffector effector;
    effector.joint = joint;
    effector.settings.position = true;
    effector.settings.orientation = matrices_;
    effector.where = source_ + ":" + std::to_string(line_);
    effectors_.push_back(std::move(effector));
    return effectors_.size() - 1;
  }

  void read_goal(Row& row) const {
    if (!matrices_) {
      for (int i = 0; i < 3; ++i) row.goal.position[i] = number(fields_[3 + static_cast<std::size_t>(i)], "coordinate");
      return;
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
  }

  // Every row's time must be its frame's on the rate of the first two frames.
  void check_time(const Row& row) const {
    const double expected = rate_ ? t0_ + rate_->time(row.frame - first_frame_) : t0_;
    const double slack = rate_ ? 1e-6 * rate_->seconds_per_frame() : 1e-9 * std::max(1.0, std::abs(t0_));
    if (std::abs(row.time - expected) > slack) {
      throw InputError(at_position(source_, row.line, 1,
                                   "time " + format_number(row.time) + " of frame " + std::to_string(row.frame) + " is not " +
                                       format_number(expected) + ": a target file's times must be of one frame rate"));
    }
  }

  TextWindow window_;
  std::string source_;
  std::size_t cursor_ = 0;
  std::size_t line_ = 0;
  bool matrices_ = false;
  std::vector<Field> fields_;
  std::vector<IkTargetEffector> effectors_;
  std::map<std::string, std::size_t, std::less<>> index_;
  std::deque<Row> queue_;        // rows read and not yet placed in a frame
  std::size_t first_frame_ = 0;
  std::size_t last_frame_ = 0;
  std::size_t produced_ = 0;     // frames given so far
  double t0_ = 0.0;
  std::optional<FrameRate> rate_;
  std::size_t rate_line_ = 0;
};

// JSON targets, read whole, given a block at a time.
class WholeTargets final : public IkTargetSource {
 public:
  explicit WholeTargets(IkTargets targets) : targets_(std::move(targets)) {}
  [[nodiscard]] const std::string& source() const override { return targets_.source; }
  [[nodiscard]] const std::vector<IkTargetEffector>& effectors() const override { return targets_.effectors; }
  [[nodiscard]] std::optional<FrameRate> rate() const override { return targets_.rate; }
  [[nodiscard]] std::optional<std::size_t> frame_count() const override { return targets_.frames; }
  std::size_t next(std::size_t max, std::vector<IkGoal>& goals, std::vector<std::size_t>& lines) override {
    const std::size_t n = targets_.effectors.size();
    const std::size_t count = std::min(max, targets_.frames - next_);
    goals.assign(targets_.goals.begin() + static_cast<std::ptrdiff_t>(next_ * n),
                 targets_.goals.begin() + static_cast<std::ptrdiff_t>((next_ + count) * n));
    lines.assign(targets_.lines.begin() + static_cast<std::ptrdiff_t>(next_), targets_.lines.begin() + static_cast<std::ptrdiff_t>(next_ + count));
    next_ += count;
    return count;
  }

 private:
  IkTargets targets_;
  std::size_t next_ = 0;
};

bool is_json(std::string_view text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  return start != std::string_view::npos && text[start] == '{';
}

}  // namespace

Diagnostic IkTargetSource::at_line(std::size_t line, std::string message) const {
  return line != 0 ? at_position(source(), line, 1, std::move(message)) : in_file(source(), std::move(message));
}

std::unique_ptr<IkTargetSource> open_ik_targets(InputStream& input) {
  std::string head;
  (void)input.read_more(head, kSniffBytes);
  if (is_json(head)) {
    input.read_rest(head);
    return std::make_unique<WholeTargets>(read_ik_targets_json(head, input.display_name()));
  }
  return std::make_unique<CsvTargetStream>(TextWindow(input, std::move(head)), input.display_name());
}

std::unique_ptr<IkTargetSource> open_ik_targets(std::string_view text, const std::string& source) {
  if (is_json(text)) return std::make_unique<WholeTargets>(read_ik_targets_json(text, source));
  return std::make_unique<CsvTargetStream>(TextWindow(text), source);
}

IkTargets read_ik_targets(std::string_view text, const std::string& source) {
  if (is_json(text)) return read_ik_targets_json(text, source);
  CsvTargetStream stream(TextWindow(text), source);
  IkTargets targets;
  targets.source = source;
  targets.effectors = stream.effectors();
  targets.rate = stream.rate();
  std::vector<IkGoal> goals;
  std::vector<std::size_t> lines;
  while (const std::size_t count = stream.next(4096, goals, lines)) {
    targets.goals.insert(targets.goals.end(), goals.begin(), goals.end());
    targets.lines.insert(targets.lines.end(), lines.begin(), lines.end());
    for (std::size_t f = 0; f < count; ++f) targets.frames_without_targets += lines[f] == 0 ? 1 : 0;
    targets.frames += count;
  }
  return targets;
}

}  // namespace posec
