// Reads posec-pose JSON (object rows or dense rows with named columns) as it arrives: the header
// keys into a small DOM, checked as a whole, then the rows a piece at a time. The problems are
// those a check of the whole document finds, in its order: the header's, then the rows' (each
// row's in the order of its keys, as a JSON object lists them), at most about 50.
#include <algorithm>
#include <memory>
#include <optional>

#include "base/suggest.hpp"
#include "formats/json_document.hpp"
#include "formats/json_pull.hpp"
#include "formats/pose_finish.hpp"
#include "formats/text_window.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/pose_reader.hpp"

namespace posec {

namespace {

using json::child;
using json::Json;
using json::Problems;
using json::PullParser;
using json::Token;

// Stop listing after this many problems: a wrong file would otherwise print one line per value.
constexpr std::size_t kMaxProblems = 50;
// Frames handed out at a time, as the CSV reader does.
constexpr std::size_t kPieceFrames = 1024;

enum class Kind : std::uint8_t { Number, Null, Boolean, String, Array, Object };

Kind kind_of(Token token) {
  switch (token) {
    case Token::Number: return Kind::Number;
    case Token::Null: return Kind::Null;
    case Token::True:
    case Token::False: return Kind::Boolean;
    case Token::String: return Kind::String;
    case Token::BeginArray: return Kind::Array;
    default: return Kind::Object;
  }
}

// As json::type_name names a DOM value.
const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::Null: return "null";
    case Kind::Boolean: return "a boolean";
    case Kind::String: return "a string";
    case Kind::Object: return "an object";
    case Kind::Array: return "an array";
    default: return "a number";
  }
}

std::vector<std::string> all_dof_names(const Skeleton& skeleton) {
  std::vector<std::string> names;
  for (const Dof& dof : skeleton.dofs()) names.push_back(dof.full_name);
  return names;
}

struct Header {
  FrameRate rate = FrameRate::per_second(30.0);
  AngleUnit angle_unit = AngleUnit::Degree;
};

// `document` holds the top-level keys, with the values of those the header is made of.
Header read_header(Problems& p, const Json& document, const Skeleton* skeleton, const PoseReadOptions& options) {
  Header header;
  header.rate = FrameRate::per_second(options.default_fps);
  if (skeleton != nullptr) header.angle_unit = skeleton->angle_unit();
  p.check_keys(document, "", {"format", "version", "fps", "frame_time", "units", "dofs", "frames"});
  p.check_header(document, "posec-pose", 1);
  const auto fps = p.number_at(document, "", "fps", false);
  const auto frame_time = p.number_at(document, "", "frame_time", false);
  if (fps && frame_time) {
    p.add("/frame_time", "give \"fps\" or \"frame_time\", not both");
  } else if (fps) {
    if (!(*fps >= kMinFps && *fps <= kMaxFps)) {
      p.add("/fps", "fps " + format_number(*fps) + " is outside " + format_number(kMinFps) + " to " + format_number(kMaxFps));
    } else {
      header.rate = FrameRate::per_second(*fps);
    }
  } else if (frame_time) {
    if (!(*frame_time >= 1.0 / kMaxFps && *frame_time <= 1.0 / kMinFps)) {
      p.add("/frame_time", "frame_time " + format_number(*frame_time) + " s is outside " +
                               format_number(1.0 / kMaxFps) + " to " + format_number(1.0 / kMinFps) + " s");
    } else {
      header.rate = FrameRate::period(*frame_time);
    }
  }
  if (const auto it = document.find("units"); it != document.end() && p.expect_object(*it, "/units")) {
    p.check_keys(*it, "/units", {"length", "angle"});
    if (auto angle = p.string_at(*it, "/units", "angle", false)) {
      if (auto unit = parse_angle_unit(*angle)) {
        header.angle_unit = *unit;
      } else {
        p.add("/units/angle", "unknown angle unit \"" + *angle + "\": expected deg or rad");
      }
    }
    if (auto length = p.string_at(*it, "/units", "length", false)) {
      const auto unit = parse_length_unit(*length);
      if (!unit) {
        p.add("/units/length", "unknown length unit \"" + *length + "\": expected m, cm, mm, in or ft");
      } else if (skeleton != nullptr && *unit != skeleton->length_unit()) {
        p.add("/units/length", "the pose file's lengths are in " + *length + " but the skeleton's are in " +
                                   std::string(to_string(skeleton->length_unit())));
      }
    }
  }
  if (options.fps_override) header.rate = FrameRate::per_second(*options.fps_override);
  return header;
}

// What "frames" held, as far as the checks before the rows need it.
enum class FramesShape { Missing, NotRows, Rows };

// The checks before the rows: "frames" itself and the names in "dofs", giving the Φ index of each
// column of dense rows. False when the rows are not to be read.
bool check_frames(Problems& p, const Json& document, FramesShape shape, bool dense, const Skeleton* skeleton,
                  const std::vector<std::string>& names, std::vector<std::int64_t>& columns) {
  columns.clear();
  if (shape == FramesShape::Missing) {
    p.add("", "missing required key \"frames\"");
    return false;
  }
  if (shape == FramesShape::NotRows) {
    p.add("/frames", "expected a non-empty array of frames");
    return false;
  }
  const auto dofs = document.find("dofs");
  if (!dense) {
    if (dofs != document.end()) {
      p.add("/dofs", "\"dofs\" names the columns of dense (array) frames; these frames are objects");
    }
    return true;
  }
  if (dofs == document.end()) {
    p.add("", "dense frames (arrays) need \"dofs\" naming their columns");
    return false;
  }
  if (!dofs->is_array()) {
    p.add("/dofs", "expected an array of DoF names, got " + json::type_name(*dofs));
    return false;
  }
  std::vector<bool> used(skeleton ? skeleton->dofs().size() : 0, false);
  for (std::size_t i = 0; i < dofs->size(); ++i) {
    const Json& name = (*dofs)[i];
    const std::string at = child("/dofs", i);
    columns.push_back(-1);
    if (!name.is_string()) {
      p.add(at, "expected a DoF name, got " + json::type_name(name));
      continue;
    }
    if (skeleton == nullptr) continue;
    const std::string text = name.get<std::string>();
    const auto index = skeleton->find_dof(text);
    if (!index) {
      p.add(at, "unknown DoF \"" + text + "\"" + suggestion_suffix(text, names));
    } else if (used[*index]) {
      p.add(at, "DoF \"" + text + "\" is listed twice");
    } else {
      used[*index] = true;
      columns.back() = static_cast<std::int64_t>(*index);
    }
  }
  return true;
}

struct RowProblem {
  std::size_t frame;
  std::string key;  // object rows list their problems in key order
  std::string pointer;
  std::string message;
};

// One row at a time: its values into the frame, its problems into a list kept in file order.
class RowReader {
 public:
  // `to_skeleton`: per DoF, the factor from the file's unit to the skeleton's (empty: none to apply).
  RowReader(const Skeleton* skeleton, const std::vector<std::string>& names, bool dense,
            std::vector<std::int64_t> columns, std::vector<double> to_skeleton)
      : skeleton_(skeleton), names_(names), dense_(dense), columns_(std::move(columns)),
        to_skeleton_(std::move(to_skeleton)) {}

  // Once so many problems are listed, later rows cannot add to the report.
  [[nodiscard]] bool full() const { return problems_.size() >= kMaxProblems; }
  [[nodiscard]] const std::vector<RowProblem>& problems() const { return problems_; }

  // Starts frame `frame`, whose values (at rest, the skeleton's units) are at `values`, or nowhere.
  void begin(std::size_t frame, Kind kind, double* values) {
    frame_ = frame;
    values_ = values;
    count_ = 0;
    row_.clear();
    wrong_ = kind != (dense_ ? Kind::Array : Kind::Object);
    if (wrong_) {
      add({}, at(), std::string("expected ") + (dense_ ? "an array" : "an object") + " like the first frame, got " +
                        kind_name(kind));
    }
  }
  void item(std::string_view key, Kind kind, double x) {
    if (wrong_) return;
    if (dense_) {
      const std::size_t c = count_++;
      if (c >= columns_.size()) return;  // the row's length is the problem
      if (kind != Kind::Number) {
        add({}, child(at(), c), std::string("expected a number, got ") + kind_name(kind));
      } else if (columns_[c] >= 0 && values_ != nullptr) {
        store(static_cast<std::size_t>(columns_[c]), x);
      }
      return;
    }
    if (kind != Kind::Number) add(key, child(at(), key), std::string("expected a number, got ") + kind_name(kind));
    if (skeleton_ == nullptr) return;
    const auto index = skeleton_->find_dof(key);
    if (!index) {
      add(key, child(at(), key), "unknown DoF \"" + std::string(key) + "\"" + suggestion_suffix(key, names_));
    } else if (kind == Kind::Number && values_ != nullptr) {
      store(*index, x);
    }
  }
  void end() {
    if (!wrong_ && dense_ && count_ != columns_.size()) {
      row_.clear();
      add({}, at(), "expected " + std::to_string(columns_.size()) + " values (one per name in \"dofs\"), got " +
                        std::to_string(count_));
    }
    if (!dense_) {
      std::stable_sort(row_.begin(), row_.end(), [](const RowProblem& a, const RowProblem& b) { return a.key < b.key; });
    }
    for (RowProblem& problem : row_) problems_.push_back(std::move(problem));
  }

 private:
  [[nodiscard]] std::string at() const { return child("/frames", frame_); }
  // A file value in the skeleton's units: only what the file gives is converted, so rest values
  // stay exactly the skeleton's.
  void store(std::size_t dof, double x) { values_[dof] = to_skeleton_.empty() ? x : x * to_skeleton_[dof]; }
  void add(std::string_view key, std::string pointer, std::string message) {
    row_.push_back({frame_, std::string(key), std::move(pointer), std::move(message)});
  }

  const Skeleton* skeleton_;
  const std::vector<std::string>& names_;
  bool dense_;
  std::vector<std::int64_t> columns_;
  std::vector<double> to_skeleton_;
  std::size_t frame_ = 0;
  double* values_ = nullptr;
  std::size_t count_ = 0;
  bool wrong_ = false;
  std::vector<RowProblem> row_;
  std::vector<RowProblem> problems_;
};

// Rows kept until the top-level object ends, for when keys that decide how to read them ("units",
// "dofs") come after "frames": each row's kind, then each item's kind, number and key.
class HeldRows {
 public:
  void begin(Kind kind) { kinds_.push_back(static_cast<std::uint8_t>(kBegin + static_cast<int>(kind))); }
  void item(std::string_view key, Kind kind, double x, bool object) {
    kinds_.push_back(static_cast<std::uint8_t>(kind));
    if (kind == Kind::Number) numbers_.push_back(x);
    if (object) keys_.emplace_back(key);
  }
  void end() { kinds_.push_back(kEnd); }

  // Hands the rows to `begin(kind)`, `item(key, kind, x)` and `end()`, in file order.
  template <class Begin, class Item, class End>
  void replay(Begin&& begin, Item&& item, End&& end) const {
    std::size_t number = 0;
    std::size_t key = 0;
    bool object = false;
    for (const std::uint8_t k : kinds_) {
      if (k == kEnd) {
        end();
      } else if (k >= kBegin) {
        const auto kind = static_cast<Kind>(k - kBegin);
        object = kind == Kind::Object;
        begin(kind);
      } else {
        const auto kind = static_cast<Kind>(k);
        const double x = kind == Kind::Number ? numbers_[number++] : 0.0;
        item(object ? std::string_view(keys_[key++]) : std::string_view(), kind, x);
      }
    }
  }

 private:
  static constexpr std::uint8_t kBegin = 16;
  static constexpr std::uint8_t kEnd = 255;
  std::vector<std::uint8_t> kinds_;
  std::vector<double> numbers_;
  std::vector<std::string> keys_;
};

// Whether a pose document's last bytes, `end`, show "frames" to be its last key: the text ends in
// `]` `}` (an array closing the top-level object) right after a `]` or `}` (the last row closing).
// No other key of a valid pose file ends so ("dofs" holds strings, "units" is an object), and a
// file with an unknown key is rejected at its end anyway. Then "units" and "dofs", if the file has
// them, came before the rows, so the rows can be read as they arrive even when "units" is absent.
bool frames_end_the_text(std::string_view end) {
  auto last_non_blank = [&]() -> char {
    while (!end.empty() && (end.back() == ' ' || end.back() == '\t' || end.back() == '\r' || end.back() == '\n')) {
      end.remove_suffix(1);
    }
    if (end.empty()) return '\0';
    const char c = end.back();
    end.remove_suffix(1);
    return c;
  };
  if (last_non_blank() != '}' || last_non_blank() != ']') return false;
  const char row_end = last_non_blank();
  return row_end == ']' || row_end == '}';
}

class PoseJsonStream final : public PoseStream {
 public:
  // `frames_last`: the text's end shows that "frames" is the last key (see frames_end_the_text).
  PoseJsonStream(TextWindow window, std::string source, const Skeleton* skeleton, const PoseReadOptions& options,
                 const Warnings& warnings, bool frames_last = false)
      : source_(std::move(source)),
        skeleton_(skeleton),
        options_(options),
        warnings_(warnings),
        window_(std::move(window)),
        parser_(window_, source_),
        rate_(FrameRate::per_second(options.fps_override.value_or(options.default_fps))) {
    frames_last_ = frames_last;
    if (skeleton_ != nullptr) {
      names_ = all_dof_names(*skeleton_);
      for (const Dof& dof : skeleton_->dofs()) needs_units_ |= dof.kind == DofKind::Angle;
    }
  }

  [[nodiscard]] const std::string& source() const override { return source_; }
  std::size_t next(FrameValues& values) override {
    while (out_count_ == 0 && !ended_) advance();
    const std::size_t count = out_count_;
    out_count_ = 0;
    values.swap(out_);
    out_.clear();
    return count;
  }
  [[nodiscard]] FrameRate rate() const override { return rate_; }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return at_pointer(source_, child("/frames", frame), std::move(message));
  }
  [[nodiscard]] std::uint64_t bytes_read() const override { return bytes_; }

 private:
  enum class Phase { Start, Keys, Rows };

  // Reads on until a piece of frames is ready or the document has ended.
  void advance() {
    while (true) {
      switch (phase_) {
        case Phase::Start: {
          const Token token = parser_.next();
          if (token != Token::BeginObject) {
            top_ = kind_of(token);
            skip(token);
            finish();
            return;
          }
          phase_ = Phase::Keys;
          break;
        }
        case Phase::Keys: {
          if (parser_.next() == Token::EndObject) {
            finish();
            return;
          }
          const std::string key(parser_.text());
          const bool first = !header_.contains(key);
          if (first) header_[key] = nullptr;
          if (key == "frames" && first) {
            start_frames();
          } else if (first && (key == "format" || key == "version" || key == "fps" || key == "frame_time" || key == "units" ||
                               key == "dofs")) {
            header_[key] = read_value(parser_.next());
          } else {
            skip(parser_.next());  // an unknown key, or a repeated one (the parser reports it)
          }
          break;
        }
        case Phase::Rows: {
          const Token token = parser_.next();
          if (token == Token::EndArray) {
            phase_ = Phase::Keys;
            break;
          }
          read_row(token);
          if (!held_ && piece_count_ == kPieceFrames) {
            deliver();
            if (out_count_ > 0) return;
          }
          break;
        }
      }
    }
  }

  // The value of "frames": its first row tells dense from object rows, and whether the keys read
  // so far say how to read them; if they do, rows are read as they come, else held to the end.
  void start_frames() {
    const Token token = parser_.next();
    if (token != Token::BeginArray) {
      shape_ = FramesShape::NotRows;
      skip(token);
      return;
    }
    const Token first = parser_.next();
    if (first == Token::EndArray) {
      shape_ = FramesShape::NotRows;
      return;
    }
    shape_ = FramesShape::Rows;
    dense_ = first == Token::BeginArray;
    held_ = (needs_units_ && !header_.contains("units") && !frames_last_) || (dense_ && !header_.contains("dofs"));
    if (!held_) {
      // "format" and "version" may yet come: until they do, take them as right, so that the
      // problems found now are problems of the file whatever follows. (Stand-ins in the header
      // itself: a copy of a deeply nested value would recurse.)
      std::vector<std::string> stand_ins;
      for (const auto& [key, value] : {std::pair{"format", Json("posec-pose")}, std::pair{"version", Json(1)}}) {
        if (!header_.contains(key)) {
          header_[key] = value;
          stand_ins.emplace_back(key);
        }
      }
      Problems p(source_);
      const Header header = read_header(p, header_, skeleton_, options_);
      std::vector<std::int64_t> columns;
      const bool read = check_frames(p, header_, shape_, dense_, skeleton_, names_, columns);
      for (const std::string& key : stand_ins) header_.erase(key);
      failed_ = failed_ || !p.empty();
      rate_ = header.rate;
      prepare(header, read, std::move(columns));
    }
    phase_ = Phase::Rows;
    read_row(first);
  }

  // Units, rest frame and finisher for the rows; a RowReader if they are read.
  void prepare(const Header& header, bool read, std::vector<std::int64_t> columns) {
    std::vector<double> to_skeleton;
    if (skeleton_ != nullptr) {
      rest_ = skeleton_->rest_pose();
      // The file's angles, when in another unit than the skeleton's, are converted as they are read.
      if (const double factor = angle_factor(header.angle_unit, skeleton_->angle_unit()); factor != 1.0) {
        for (const Dof& dof : skeleton_->dofs()) to_skeleton.push_back(dof.kind == DofKind::Angle ? factor : 1.0);
      }
      // The warning waits for the end: a file with an error anywhere gives none.
      finisher_.emplace(*skeleton_, source_, Warnings{&hold_warning, this});
    }
    if (read) rows_.emplace(skeleton_, names_, dense_, std::move(columns), std::move(to_skeleton));
  }

  static void hold_warning(void* self, const std::string& message) {
    static_cast<PoseJsonStream*>(self)->warning_ = message;
  }

  void read_row(Token token) {
    const Kind kind = kind_of(token);
    row_begin(kind);
    if (token == Token::BeginArray || token == Token::BeginObject) {
      const bool object = token == Token::BeginObject;
      const std::size_t depth = parser_.depth();
      while (true) {
        Token item = parser_.next();
        if (parser_.depth() < depth) break;  // the row's end
        if (object) {
          key_.assign(parser_.text());
          item = parser_.next();
        }
        const Kind item_kind = kind_of(item);
        const double x = item == Token::Number ? parser_.number() : 0.0;
        skip(item);
        row_item(key_, item_kind, x, object);
      }
    }
    row_end();
  }

  void row_begin(Kind kind) {
    if (held_) {
      held_rows_.begin(kind);
      return;
    }
    if (!rows_ || rows_->full()) return;
    double* values = nullptr;
    if (skeleton_ != nullptr && !failed_) {
      values_.insert(values_.end(), rest_.begin(), rest_.end());
      values = values_.data() + values_.size() - rest_.size();
    }
    rows_->begin(frames_, kind, values);
  }
  void row_item(std::string_view key, Kind kind, double x, bool object) {
    if (held_) {
      held_rows_.item(key, kind, x, object);
    } else if (rows_ && !rows_->full()) {
      rows_->item(key, kind, x);
    }
  }
  void row_end() {
    if (held_) {
      held_rows_.end();
    } else if (rows_ && !rows_->full()) {
      rows_->end();
      failed_ = failed_ || !rows_->problems().empty();
    }
    failed_ = failed_ || parser_.has_duplicates();
    ++frames_;
    ++piece_count_;
  }

  // Finishes the piece and hands it out, unless the file is known to be wrong.
  void deliver() {
    const std::size_t first = frames_ - piece_count_;
    const std::size_t count = piece_count_;
    piece_count_ = 0;
    if (failed_ || skeleton_ == nullptr || count == 0 || !finisher_) {
      values_.clear();
      return;
    }
    try {
      finisher_->finish(values_, first, [this](std::size_t frame, std::string message) {
        return locate(frame, std::move(message));
      });
    } catch (const InputError& error) {
      // Reported only if the rest of the file holds nothing a check of the whole would report first.
      finisher_error_.emplace(error);
      failed_ = true;
      values_.clear();
      return;
    }
    out_.swap(values_);
    values_.clear();
    out_count_ = count;
    bytes_ = parser_.offset();
  }

  // The document has ended: its problems, in the order a check of the whole gives them, and else
  // the last frames.
  void finish() {
    ended_ = true;
    (void)parser_.next();  // the end of the text: syntax errors after the document, then duplicate keys
    bytes_ = parser_.offset();
    Problems p(source_);
    if (top_ != Kind::Object) {
      p.add("", std::string("expected an object, got ") + kind_name(top_));
      p.throw_if_any();
    }
    const Header header = read_header(p, header_, skeleton_, options_);
    rate_ = header.rate;
    std::vector<std::int64_t> columns;
    const bool read = check_frames(p, header_, shape_, dense_, skeleton_, names_, columns);
    if (held_) {
      held_ = false;
      prepare(header, read, std::move(columns));
      frames_ = 0;
      piece_count_ = 0;
      held_rows_.replay([&](Kind kind) { row_begin(kind); },
                        [&](std::string_view key, Kind kind, double x) { row_item(key, kind, x, false); },
                        [&] { row_end(); });
    }
    if (read && rows_) {
      std::size_t frame = SIZE_MAX;
      for (const RowProblem& problem : rows_->problems()) {
        if (problem.frame != frame) {
          frame = problem.frame;
          if (p.size() >= kMaxProblems) break;
        }
        p.add(problem.pointer, problem.message);
      }
    }
    p.throw_if_any();
    if (finisher_error_) throw *finisher_error_;
    deliver();
    if (finisher_error_) throw *finisher_error_;
    if (warning_) warnings_(*warning_);
  }

  // Skips the value that `token` starts.
  void skip(Token token) {
    if (token != Token::BeginArray && token != Token::BeginObject) return;
    const std::size_t depth = parser_.depth();
    while (parser_.depth() >= depth) (void)parser_.next();
  }

  // The value that `token` starts, as a DOM, built without recursion.
  Json read_value(Token token) {
    auto scalar = [&](Token t) -> Json {
      switch (t) {
        case Token::String: return Json(std::string(parser_.text()));
        case Token::Number: return parser_.number_json();
        case Token::True: return Json(true);
        case Token::False: return Json(false);
        case Token::BeginArray: return Json::array();
        case Token::BeginObject: return Json::object();
        default: return Json(nullptr);
      }
    };
    Json root = scalar(token);
    if (token != Token::BeginArray && token != Token::BeginObject) return root;
    std::vector<Json*> open{&root};
    std::string key;
    while (!open.empty()) {
      const Token t = parser_.next();
      if (t == Token::EndArray || t == Token::EndObject) {
        open.pop_back();
        continue;
      }
      if (t == Token::Key) {
        key.assign(parser_.text());
        continue;
      }
      Json& parent = *open.back();
      Json* slot = nullptr;
      if (parent.is_array()) {
        parent.push_back(scalar(t));
        slot = &parent.back();
      } else {
        slot = &parent[key];
        *slot = scalar(t);
      }
      if (t == Token::BeginArray || t == Token::BeginObject) open.push_back(slot);
    }
    return root;
  }

  std::string source_;
  const Skeleton* skeleton_;
  PoseReadOptions options_;
  Warnings warnings_;
  TextWindow window_;
  PullParser parser_;
  std::vector<std::string> names_;
  bool needs_units_ = false;  // the skeleton has angles, so "units" decides values

  Phase phase_ = Phase::Start;
  Kind top_ = Kind::Object;
  Json header_ = Json::object();  // the top-level keys; the header's with their values
  FramesShape shape_ = FramesShape::Missing;
  bool dense_ = false;
  bool held_ = false;
  HeldRows held_rows_;
  bool frames_last_ = false;
  std::optional<RowReader> rows_;
  std::vector<double> rest_;  // the skeleton's units
  std::optional<FrameFinisher> finisher_;
  std::string key_;

  std::size_t frames_ = 0;       // rows read
  std::size_t piece_count_ = 0;  // of them, in values_
  FrameValues values_;
  FrameValues out_;
  std::size_t out_count_ = 0;
  bool failed_ = false;  // an error will be reported: hand out no more frames
  std::optional<InputError> finisher_error_;
  std::optional<std::string> warning_;
  FrameRate rate_;
  std::uint64_t bytes_ = 0;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<PoseStream> open_pose_json_stream(InputStream& input, std::string head, const Skeleton& skeleton,
                                                  const PoseReadOptions& options, const Warnings& warnings) {
  const bool last = frames_end_the_text(input.tail(256));
  return std::make_unique<PoseJsonStream>(TextWindow(input, std::move(head)), input.display_name(), &skeleton,
                                          options, warnings, last);
}

Clip read_pose_json(std::string_view text, const std::string& source, const Skeleton& skeleton,
                    const PoseReadOptions& options, const Warnings& warnings) {
  const bool last = frames_end_the_text(text.substr(text.size() - std::min<std::size_t>(text.size(), 256)));
  PoseJsonStream stream(TextWindow(text), source, &skeleton, options, warnings, last);
  return read_all(stream, skeleton.dof_count());
}

void check_pose_json_structure(std::string_view text, const std::string& source) {
  PoseJsonStream stream(TextWindow(text), source, nullptr, PoseReadOptions{}, Warnings{});
  FrameValues values;
  while (stream.next(values) > 0) {
  }
}

}  // namespace posec
