// A BVH as a frame source. A long one is parsed on a thread of its own, a few pieces ahead of the
// consumer (FK, a writer), so parsing overlaps their work and the motion is never held whole; a
// short one is read whole on the caller's thread, where a thread would cost more than it saves.

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "formats/bvh_frame_sink.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/formats/format_table.hpp"

namespace posec {

namespace {

class BvhReadAhead final : public FrameSource, public BvhFrameSink {
 public:
  BvhReadAhead(InputStream& input, std::string head, const ReadOptions& options)
      : input_size_(input.size()), bvh_(options.bvh) {
    // The motion is parsed on the run's threads while the consumer waits for it (parse_threads),
    // which the shared pool divides between this reader and the consumer.
    bvh_.threads = options.threads;
    reader_ = std::jthread([this, &input, head = std::move(head), &options]() mutable {
      try {
        (void)read_bvh(input, std::move(head), bvh_, options.warnings, this);
      } catch (const Cancelled&) {
      } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      ended_ = true;
      changed_.notify_all();
    });
  }
  ~BvhReadAhead() override {
    {
      std::lock_guard lock(mutex_);
      cancelled_ = true;
      changed_.notify_all();
    }
    reader_.join();
  }
  BvhReadAhead(const BvhReadAhead&) = delete;
  BvhReadAhead& operator=(const BvhReadAhead&) = delete;

  // The document without its frames, once the header is read; throws what the reader threw.
  const BvhDocument& document() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return document_ || ended_; });
    if (!document_) rethrow_or_fail();
    return *document_;
  }
  [[nodiscard]] const Skeleton& skeleton() override { return document().skeleton; }
  [[nodiscard]] FrameRate rate() override { return document().clip.rate; }

  // The tracks are sized from the Frames: line, bounded by what the file's size can hold (two bytes
  // a number), never by the claim alone.
  std::size_t expected_frames() override {
    const std::size_t dofs = std::max<std::size_t>(document().skeleton.dof_count(), 1);
    const double provable = input_size_ ? static_cast<double>(*input_size_ / (2 * dofs) + 1) : 0.0;
    return static_cast<std::size_t>(std::min(document().declared_frames, provable));
  }

  std::size_t next(FrameValues& values) override {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !pieces_.empty() || ended_; });
    if (pieces_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return 0;
    }
    // The caller's last piece goes back to be refilled: fresh buffers would page-fault every time.
    if (values.capacity() > 0) spare_.push_back(std::move(values));
    values = std::move(pieces_.front().first);
    const std::size_t count = pieces_.front().second;
    pieces_.pop_front();
    changed_.notify_all();
    return count;
  }

 private:
  struct Cancelled {};
  static constexpr std::size_t kPiecesAhead = 3;

  void begin(const BvhDocument& document) override {
    std::lock_guard lock(mutex_);
    document_ = document;
    changed_.notify_all();
  }
  void frames(std::span<const double> values, std::size_t count) override {
    FrameValues piece(values.begin(), values.end());
    take_frames(piece, piece.size(), count);
  }
  // The parsed vector itself becomes the piece, and a spent one goes back to the reader: no copy,
  // and no fresh memory to fault in.
  void take_frames(FrameValues& values, std::size_t /*value_count*/, std::size_t count) override {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return pieces_.size() < kPiecesAhead || cancelled_; });
    if (cancelled_) throw Cancelled{};
    pieces_.emplace_back(std::move(values), count);
    values.clear();
    if (!spare_.empty()) {
      values = std::move(spare_.back());
      spare_.pop_back();
    }
    changed_.notify_all();
  }
  unsigned parse_threads(unsigned most) override {
    std::lock_guard lock(mutex_);
    return pieces_.empty() ? most : 1;
  }
  [[noreturn]] void rethrow_or_fail() {
    if (error_) std::rethrow_exception(error_);
    throw InputError(in_file("<bvh>", "the BVH reader ended without a header"));
  }

  std::optional<std::uint64_t> input_size_;
  BvhReadOptions bvh_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<BvhDocument> document_;
  std::deque<std::pair<FrameValues, std::size_t>> pieces_;
  std::vector<FrameValues> spare_;  // pieces handed back, to be refilled
  std::exception_ptr error_;
  bool ended_ = false;
  bool cancelled_ = false;
  std::jthread reader_;  // last: joined before the members it uses go
};

// A BVH this long is always read ahead, so that its motion is never held; a shorter one is when
// longer than ReadOptions::read_ahead_from_bytes (by default the reader's one-megabyte piece) and
// a core is free for the reader.
constexpr std::uint64_t kReadAheadAlways = std::uint64_t{64} << 20;

}  // namespace

OpenedInput open_bvh_input(InputStream& input, std::string head, const ReadOptions& options) {
  OpenedInput opened;
  opened.clip_name = clip_name_of(input.display_name());
  opened.files_read.push_back(input.path());
  const std::uint64_t size = input.size().value_or(UINT64_MAX);
  if (options.bvh.keep_going == nullptr &&
      (size >= kReadAheadAlways || (options.threads != 1 && size >= options.read_ahead_from_bytes))) {
    auto ahead = std::make_unique<BvhReadAhead>(input, std::move(head), options);
    opened.euler_order = ahead->document().euler_order;
    opened.frames = std::move(ahead);
    return opened;
  }
  BvhDocument document = read_bvh(input, std::move(head), options.bvh, options.warnings);
  opened.euler_order = document.euler_order;
  opened.frames = std::make_unique<HeldClip>(std::move(document.skeleton), std::move(document.clip));
  return opened;
}

}  // namespace posec

namespace posec {

namespace {
// Checking a BVH needs every frame read, none kept.
class DiscardedFrames final : public BvhFrameSink {
 public:
  void begin(const BvhDocument&) override {}
  void frames(std::span<const double>, std::size_t) override {}
};
}  // namespace

void check_bvh_file(InputStream& input, std::string head, const CheckOptions& options) {
  BvhReadOptions bvh = options.read.bvh;
  bvh.keep_going = options.problems;
  bvh.threads = options.read.threads;
  DiscardedFrames discarded;
  (void)read_bvh(input, std::move(head), bvh, options.read.warnings, &discarded);
}

}  // namespace posec
