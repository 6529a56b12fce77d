// A text that a reader parses from the front: either held whole, or read from a stream a piece at
// a time, so a long file is parsed without holding all of it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "posec/formats/input.hpp"

namespace posec {

class TextWindow {
 public:
  explicit TextWindow(std::string_view whole) : whole_(whole) {}
  TextWindow(InputStream& stream, std::string head) : stream_(&stream), buffer_(std::move(head)) {}

  // What has been read and not yet consumed.
  [[nodiscard]] std::string_view view() const {
    return stream_ == nullptr ? whole_.substr(offset_) : std::string_view(buffer_);
  }
  // True once view() reaches the end of the text.
  [[nodiscard]] bool complete() const { return stream_ == nullptr || ended_; }
  // Reads at least as much again as is held (and at least `at_least` bytes), so re-parsing a
  // growing prefix stays linear.
  void read_more(std::size_t at_least = kChunk) {
    if (complete()) return;
    if (!stream_->read_more(buffer_, std::max({kChunk, at_least, buffer_.size()}))) ended_ = true;
  }
  // Drops the first `bytes` of view(), which have been parsed.
  void consume(std::size_t bytes) {
    consumed_ += bytes;
    if (stream_ == nullptr) {
      offset_ += bytes;
    } else {
      buffer_.erase(0, bytes);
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
  std::string_view whole_;
  std::size_t offset_ = 0;
  InputStream* stream_ = nullptr;
  std::string buffer_;
  bool ended_ = false;
  std::uint64_t consumed_ = 0;
};

}  // namespace posec
