// The BVH writer as a clip writer: a BVH says its frame count before its first frame, so it takes
// its clip whole. BVH carries no unit: it is written in the one posec reads it in.
#include "posec/formats/bvh.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/output_file.hpp"

namespace posec {

namespace {

class BvhOutput final : public ClipWriter {
 public:
  explicit BvhOutput(const WriteOptions& options) : options_(options) {}

  [[nodiscard]] bool needs_whole_clips(const Skeleton&) const override { return true; }
  [[nodiscard]] bool always_needs_whole_clips() const override { return true; }
  [[nodiscard]] std::optional<LengthUnit> default_length_unit() const override { return options_.bvh_units; }
  void set_threads(unsigned) override {}

  void write(const Skeleton& skeleton, std::span<const WriterClip> clips) override {
    BvhWriteOptions bvh = options_.bvh;
    bvh.progress = options_.progress;
    OutputFile out(options_.output_path);
    write_bvh(out, skeleton, *clips.front().whole, bvh);
    out.commit();
  }

 private:
  const WriteOptions& options_;
};

}  // namespace

std::unique_ptr<ClipWriter> make_bvh_writer(const WriteOptions& options) { return std::make_unique<BvhOutput>(options); }

}  // namespace posec
