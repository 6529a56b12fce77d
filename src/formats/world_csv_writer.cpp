// World-matrix CSV: the header, RFC 4180 quoting of joint names, numbers via append_number.
#include "posec/formats/world_csv.hpp"

#include <algorithm>
#include <cstring>
#include <string_view>
#include <thread>
#include <vector>

#include "formats/csv_text.hpp"
#include "posec/base/parallel.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

// Room past the end of a piece of text that a fixed-size copy of it may write over.
constexpr std::size_t kCopySlack = 48;

// Copies text (room for kCopySlack more characters at `at`) and returns its end: a copy of fixed
// size where the text fits in one, which compiles to a few moves where a copy of the text's own
// length was a library call for each field of each row.
char* put_field(char* at, std::string_view text, const char* padded) {
  if (text.size() <= kCopySlack) {
    std::memcpy(at, padded, kCopySlack);
    return at + text.size();
  }
  return std::copy(text.begin(), text.end(), at);
}

}  // namespace

WorldCsvWriter::WorldCsvWriter(OutputFile& out, const Skeleton& skeleton, FrameRate rate,
                               WorldCsvOptions options)
    : out_(out), skeleton_(skeleton), rate_(rate), options_(options) {
  for (const Joint& joint : skeleton.joints()) {
    quoted_names_.push_back(quote_csv(joint.name));
    padded_names_.push_back(quoted_names_.back());
    padded_names_.back().resize(quoted_names_.back().size() + kCopySlack);  // room for put_field
  }
  out_.write(options_.layout == CsvLayout::Matrices
                 ? "frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,"
                   "m33\n"
                 : "frame,time,joint,x,y,z\n");
}

void WorldCsvWriter::write_frames(std::size_t first_frame, std::size_t frame_count,
                                  std::span<const Affine> world) {
  // Number formatting is most of the cost of a CSV, so frames are formatted on several threads,
  // each piece into its own text, and written in order: the bytes do not depend on the thread
  // count. The texts of the frames before are written meanwhile, as one more task of the same loop,
  // where the cores used to wait for the kernel's copy of them (a third of the time to a file);
  // twice as many pieces as threads let the thread that writes take fewer of them.
  const std::size_t joints = skeleton_.joints().size();
  const unsigned threads = resolve_threads(options_.threads);
  const std::size_t rows = frame_count * std::max<std::size_t>(joints, 1);
  const std::size_t pieces = std::min<std::size_t>(
      {threads > 1 ? 2 * std::size_t{threads} : 1, frame_count, std::max<std::size_t>(1, rows / 2048)});
  const int set = pending_ == 0 ? 1 : 0;
  std::vector<std::string>& texts = texts_[set];
  std::vector<std::size_t>& lengths = lengths_[set];
  if (texts.size() < pieces) texts.resize(pieces);
  lengths.assign(pieces, 0);
  const std::size_t writes = pending_ >= 0 ? 1 : 0;
  const std::size_t per = pieces == 0 ? 0 : (frame_count + pieces - 1) / pieces;
  auto run = [&](std::size_t task) {
    if (task < writes) {
      write_pending();
      return;
    }
    const std::size_t piece = task - writes;
    const std::size_t begin = std::min(frame_count, piece * per);
    const std::size_t end = std::min(frame_count, begin + per);
    // Each piece is written to a string of its own stack, not to texts[piece] in place: the
    // strings sit side by side in one cache line, which every write would take from the others.
    std::string text = std::move(texts[piece]);
    lengths[piece] = format_frames(first_frame + begin, end - begin,
                                   world.subspan(begin * joints, (end - begin) * joints), text);
    texts[piece] = std::move(text);
  };
  parallel_for(pieces + writes, threads, run);
  pending_ = set;
}

void WorldCsvWriter::finish() { write_pending(); }

void WorldCsvWriter::write_pending() {
  if (pending_ < 0) return;
  const std::vector<std::size_t>& lengths = lengths_[pending_];
  for (std::size_t piece = 0; piece < lengths.size(); ++piece) {
    out_.write(std::string_view(texts_[pending_][piece].data(), lengths[piece]));
  }
  pending_ = -1;
}

std::size_t WorldCsvWriter::format_frames(std::size_t first_frame, std::size_t frame_count,
                                          std::span<const Affine> world, std::string& text) const {
  const std::size_t joints = skeleton_.joints().size();
  const int precision = options_.precision;
  const bool matrices = options_.layout == CsvLayout::Matrices;
  // Rows are written through a pointer into text, which keeps its size between calls, grown ahead
  // of each row: resizing from empty for each block filled it with zeros first.
  const std::size_t numbers = matrices ? 12 : 3;
  std::size_t used = 0;
  const std::size_t first_size = frame_count * joints * (matrices ? 220 : 80);
  if (text.size() < first_size) text.resize(first_size);
  std::string prefix;
  for (std::size_t f = 0; f < frame_count; ++f) {
    const std::size_t frame = first_frame + f;
    prefix = std::to_string(frame);
    prefix += ',';
    append_number(prefix, rate_.time(frame), precision);
    prefix += ',';
    const std::size_t prefix_size = prefix.size();
    prefix.resize(prefix_size + kCopySlack);
    const std::string_view prefix_text(prefix.data(), prefix_size);
    for (std::size_t j = 0; j < joints; ++j) {
      const std::string_view name(quoted_names_[j]);
      const std::size_t most =
          2 * kCopySlack + prefix_size + name.size() + numbers * (kNumberTextMax + 1) + 16;
      if (text.size() - used < most) {
        // Grown to what the rows left need at the rows' length so far: doubling took twice the
        // memory a block needs where the first guess fell just short.
        const std::size_t rows_done = f * joints + j;
        const std::size_t per_row = rows_done > 0 ? used / rows_done + 1 : most;
        text.resize(used + most + (frame_count * joints - rows_done) * per_row);
      }
      char* p = text.data() + used;
      p = put_field(p, prefix_text, prefix.data());
      p = put_field(p, name, padded_names_[j].data());
      const Affine& w = world[f * joints + j];
      if (matrices) {
        for (int i = 0; i < 12; ++i) {
          *p++ = ',';
          p = put_number(p, w.m[i], precision);
        }
        static constexpr char kLastRow[] = ",0,0,0,1\n";
        p = std::copy(kLastRow, kLastRow + sizeof kLastRow - 1, p);
      } else {
        for (int row = 0; row < 3; ++row) {
          *p++ = ',';
          p = put_number(p, w.m[row * 4 + 3], precision);
        }
        *p++ = '\n';
      }
      used = static_cast<std::size_t>(p - text.data());
    }
  }
  return used;
}

}  // namespace posec
