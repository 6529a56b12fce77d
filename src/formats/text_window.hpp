// A text that a reader parses from the front: either held whole, or read from a stream a piece at
// a time, so a long file is parsed without holding all of it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "posec/formats/input.hpp"

namespace posec {

class TextWindow {
 public:
  explicit TextWindow(std::string_view whole) : whole_(whole) {}
  TextWindow(InputStream& stream, std::string head) : stream_(&stream) {
    if (head.empty()) return;
    reserve(head.size());
    std::memcpy(buffer_.get(), head.data(), head.size());
    end_ = head.size();
  }

  // What has been read and not yet consumed.
  [[nodiscard]] std::string_view view() const {
    return stream_ == nullptr ? whole_.substr(offset_) : std::string_view(buffer_.get() + start_, end_ - start_);
  }
  // True once view() reaches the end of the text.
  [[nodiscard]] bool complete() const { return stream_ == nullptr || ended_; }
  // Reads at least as much again as is held (and at least `at_least` bytes), so re-parsing a
  // growing prefix stays linear. The bytes go straight from the stream into the window's buffer,
  // which is reused once its text is consumed: no second copy, and no fresh memory to fault in.
  void read_more(std::size_t at_least = kChunk) {
    if (complete()) return;
    const std::size_t held = end_ - start_;
    const std::size_t want = std::max({kChunk, at_least, held});
    reserve(want);
    const std::size_t got = stream_->read_into(buffer_.get() + end_, want);
    end_ += got;
    if (got < want) ended_ = true;
  }
  // The same, but what a pipe holds now may be less (never nothing before the end): for a reader
  // that parses whatever whole lines it has, so that a stream's frames go on as they arrive.
  void read_arrived(std::size_t at_most = kChunk) {
    if (complete()) return;
    // A whole window held and not parsed is a line longer than it: as much again, as read_more.
    if (end_ - start_ >= at_most) return read_more(at_most);
    reserve(at_most);
    end_ += stream_->read_arrived(buffer_.get() + end_, at_most);
    ended_ = stream_->ended();
  }
  // Drops the first `bytes` of view(), which have been parsed.
  void consume(std::size_t bytes) {
    consumed_ += bytes;
    if (stream_ == nullptr) {
      offset_ += bytes;
    } else {
      start_ += bytes;
    }
  }
  [[nodiscard]] std::uint64_t consumed() const { return consumed_; }
  // Bytes not yet consumed, when known.
  [[nodiscard]] std::optional<std::uint64_t> remaining() const {
    if (stream_ == nullptr) return whole_.size() - offset_;
    if (!stream_->size() || *stream_->size() < consumed_) return std::nullopt;
    return *stream_->size() - consumed_;
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;

  // Room for `more` bytes after the held text: the held text moved to the front, or a larger
  // buffer (left uninitialised, as reads fill it).
  void reserve(std::size_t more) {
    const std::size_t held = end_ - start_;
    if (end_ + more <= capacity_) return;
    if (held + more <= capacity_) {
      std::memmove(buffer_.get(), buffer_.get() + start_, held);
    } else {
      const std::size_t capacity = std::max(held + more, 2 * capacity_);
      std::unique_ptr<char[]> grown(new char[capacity]);
      if (held > 0) std::memcpy(grown.get(), buffer_.get() + start_, held);
      buffer_ = std::move(grown);
      capacity_ = capacity;
    }
    start_ = 0;
    end_ = held;
  }

  std::string_view whole_;
  std::size_t offset_ = 0;
  InputStream* stream_ = nullptr;
  std::unique_ptr<char[]> buffer_;  // bytes [start_, end_) are the view; capacity_ in all
  std::size_t start_ = 0;
  std::size_t end_ = 0;
  std::size_t capacity_ = 0;
  bool ended_ = false;
  std::uint64_t consumed_ = 0;
};

}  // namespace posec
