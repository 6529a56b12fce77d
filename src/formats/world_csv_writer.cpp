// World-matrix CSV: the header, RFC 4180 quoting of joint names, numbers via append_number.
#include "posec/formats/world_csv.hpp"

#include <algorithm>
#include <thread>
#include <vector>

#include "formats/csv_text.hpp"
#include "posec/base/parallel.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

WorldCsvWriter::WorldCsvWriter(OutputFile& out, const Skeleton& skeleton, FrameRate rate,
                               WorldCsvOptions options)
    : out_(out), skeleton_(skeleton), rate_(rate), options_(options) {
  for (const Joint& joint : skeleton.joints()) quoted_names_.push_back(quote_csv(joint.name));
  out_.write(options_.layout == CsvLayout::Matrices
                 ? "frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,"
                   "m33\n"
                 : "frame,time,joint,x,y,z\n");
}

void WorldCsvWriter::write_frames(std::size_t first_frame, std::size_t frame_count,
                                  std::span<const Affine> world) {
  // Number formatting is most of the cost of a CSV, so frames are formatted on several threads,
  // each into its own text, and written in order: the bytes do not depend on the thread count.
  const std::size_t joints = skeleton_.joints().size();
  const unsigned threads = resolve_threads(options_.threads);
  const std::size_t rows = frame_count * std::max<std::size_t>(joints, 1);
  const std::size_t workers = std::min<std::size_t>({threads, frame_count, std::max<std::size_t>(1, rows / 2048)});
  if (texts_.size() < workers) texts_.resize(workers);
  const std::size_t per = workers == 0 ? 0 : (frame_count + workers - 1) / workers;
  auto run = [&](std::size_t w) {
    const std::size_t begin = std::min(frame_count, w * per);
    const std::size_t end = std::min(frame_count, begin + per);
    // Each worker appends to a string of its own stack, not to texts_[w] in place: the workers'
    // strings sit side by side in one cache line, which every append would take from the others.
    std::string text = std::move(texts_[w]);
    text.clear();
    format_frames(first_frame + begin, end - begin, world.subspan(begin * joints, (end - begin) * joints), text);
    texts_[w] = std::move(text);
  };
  parallel_for(workers, static_cast<unsigned>(workers), run);
  for (std::size_t w = 0; w < workers; ++w) out_.write(texts_[w]);
}

void WorldCsvWriter::format_frames(std::size_t first_frame, std::size_t frame_count,
                                   std::span<const Affine> world, std::string& text) const {
  const std::size_t joints = skeleton_.joints().size();
  const int precision = options_.precision;
  const bool matrices = options_.layout == CsvLayout::Matrices;
  // Rows are written through a pointer into text, grown ahead of each row: appending number by
  // number made a library copy call of each.
  const std::size_t numbers = matrices ? 12 : 3;
  std::size_t used = 0;
  text.resize(frame_count * joints * (matrices ? 220 : 80));
  std::string prefix;
  for (std::size_t f = 0; f < frame_count; ++f) {
    const std::size_t frame = first_frame + f;
    prefix = std::to_string(frame);
    prefix += ',';
    append_number(prefix, rate_.time(frame), precision);
    prefix += ',';
    for (std::size_t j = 0; j < joints; ++j) {
      const std::string& name = quoted_names_[j];
      const std::size_t most = prefix.size() + name.size() + numbers * (kNumberTextMax + 1) + 16;
      if (text.size() - used < most) text.resize(std::max(2 * text.size(), used + most));
      char* p = text.data() + used;
      p = std::copy(prefix.begin(), prefix.end(), p);
      p = std::copy(name.begin(), name.end(), p);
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
  text.resize(used);
}

}  // namespace posec
