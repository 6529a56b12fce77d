// Text cut into pieces of whole lines for readers that parse on several threads (BVH motion, pose
// and world CSV rows), and the lines of such a piece.
#pragma once

#include <cstddef>
#include <cstring>
#include <string_view>
#include <vector>

namespace posec {

// Up to `most` pieces from the front of `text`, each of about `bytes` and ending just after a line
// feed (or at the text's end), into `pieces`: they cover the text only when `most` allows.
inline void cut_at_line_feeds(std::string_view text, std::size_t bytes, std::size_t most,
                              std::vector<std::string_view>& pieces) {
  pieces.clear();
  for (std::size_t begin = 0; begin < text.size() && pieces.size() < most;) {
    std::size_t end = begin + std::min(bytes, text.size() - begin);
    if (end < text.size()) {
      const void* feed = std::memchr(text.data() + end, '\n', text.size() - end);
      end = feed == nullptr ? text.size() : static_cast<std::size_t>(static_cast<const char*>(feed) - text.data()) + 1;
    }
    pieces.push_back(text.substr(begin, end - begin));
    begin = end;
  }
}

// The line feeds in `text`. By memchr, which the C library vectorizes: std::count measured eight
// times slower here.
inline std::size_t count_line_feeds(std::string_view text) {
  std::size_t count = 0;
  const char* const end = text.data() + text.size();
  for (const char* p = text.data(); p < end; ++p) {
    p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (p == nullptr) break;
    ++count;
  }
  return count;
}

// The lines of a text, LF or CRLF (the CR left out), counted from 1.
struct LineCursor {
  std::string_view text;
  std::size_t pos = 0;
  std::size_t line_number = 0;  // of the line next() gave last
  bool next(std::string_view& line) {
    if (pos >= text.size()) return false;
    const auto end = text.find('\n', pos);
    line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return true;
  }
};

}  // namespace posec
