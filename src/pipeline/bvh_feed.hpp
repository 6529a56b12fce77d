// A BVH's motion as a FrameFeed: the reader runs on its own thread, a few pieces ahead of the
// consumer (the glTF writer, the world-CSV writer), so parsing overlaps their work and the motion
// is never held whole.
#pragma once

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

#include "posec/formats/bvh.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/formats/gltf.hpp"

namespace posec {

class BvhFeed final : public FrameFeed, public BvhFrameSink {
 public:
  BvhFeed(InputStream& input, std::string head, const ReadOptions& options) : input_size_(input.size()) {
    reader_ = std::jthread([this, &input, head = std::move(head), &options]() mutable {
      try {
        (void)read_bvh(input, std::move(head), options.bvh, options.warnings, this);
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
  ~BvhFeed() override {
    {
      std::lock_guard lock(mutex_);
      cancelled_ = true;
      changed_.notify_all();
    }
    reader_.join();
  }
  BvhFeed(const BvhFeed&) = delete;
  BvhFeed& operator=(const BvhFeed&) = delete;

  // The document without its frames, once the header is read; throws what the reader threw.
  const BvhDocument& document() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return document_ || ended_; });
    if (!document_) rethrow_or_fail();
    return *document_;
  }

  // The tracks are sized from the Frames: line, bounded by what the file's size can hold (two bytes
  // a number), never by the claim alone.
  std::size_t expected_frames() override {
    const std::size_t dofs = std::max<std::size_t>(document().skeleton.dof_count(), 1);
    const double provable = input_size_ ? static_cast<double>(*input_size_ / (2 * dofs) + 1) : 0.0;
    return static_cast<std::size_t>(std::min(document().declared_frames, provable));
  }

  std::size_t next(std::vector<double>& values) override {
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
    std::vector<double> piece(values.begin(), values.end());
    take_frames(piece, piece.size(), count);
  }
  // The parsed vector itself becomes the piece, and a spent one goes back to the reader: no copy,
  // and no fresh memory to fault in.
  void take_frames(std::vector<double>& values, std::size_t /*value_count*/, std::size_t count) override {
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
  [[noreturn]] void rethrow_or_fail() {
    if (error_) std::rethrow_exception(error_);
    throw InputError(in_file("<bvh>", "the BVH reader ended without a header"));
  }

  std::optional<std::uint64_t> input_size_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<BvhDocument> document_;
  std::deque<std::pair<std::vector<double>, std::size_t>> pieces_;
  std::vector<std::vector<double>> spare_;  // pieces handed back, to be refilled
  std::exception_ptr error_;
  bool ended_ = false;
  bool cancelled_ = false;
  std::jthread reader_;  // last: joined before the members it uses go
};

}  // namespace posec
