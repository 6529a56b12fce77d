// Reading an input file (or standard input, named "-"): whole, or in pieces for long clips.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace posec {

struct TextInput {
  std::string path;          // as given; "-" for standard input
  std::string display_name;  // for messages: the path, or "<stdin>"
  std::string text;
};

// How much of an input's start is read to tell its format (BVH, glTF, JSON, world CSV) before the
// reader for that format takes the stream on.
inline constexpr std::size_t kSniffBytes = std::size_t{1} << 16;

// An input read in pieces, so that a reader can parse a long file without holding all of it.
class InputStream {
 public:
  // Opens path ("-": standard input). Throws InputError when it cannot be opened.
  explicit InputStream(std::string path);
  ~InputStream();
  InputStream(const InputStream&) = delete;
  InputStream& operator=(const InputStream&) = delete;

  // Appends up to `max` more bytes to `buffer`; returns false, appending nothing, at the end of the
  // input. Throws InputError when reading fails.
  bool read_more(std::string& buffer, std::size_t max);
  // Reads `max` bytes into `out`, which need not be initialised, or fewer at the end of the input;
  // returns how many. Throws InputError when reading fails.
  std::size_t read_into(char* out, std::size_t max);
  // Reads what has arrived, up to `max` bytes, into `out`: waits for the first bytes (or the end),
  // then takes what else a pipe or terminal already holds without waiting for more. From a file,
  // the same as read_into. Throws InputError when reading fails.
  std::size_t read_arrived(char* out, std::size_t max);
  // True once a read has met the end of the input.
  [[nodiscard]] bool ended() const { return ended_; }
  // Appends everything left.
  void read_rest(std::string& buffer);

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& display_name() const { return display_name_; }
  // The last `bytes` of a regular file as it was opened, read without moving the stream; empty for
  // pipes and terminals (or when it cannot be read).
  [[nodiscard]] std::string tail(std::size_t bytes) const;
  // The size of a regular file when opened; unknown for pipes and terminals.
  [[nodiscard]] std::optional<std::uint64_t> size() const { return size_; }

 private:
  std::size_t read_some(char* out, std::size_t max, bool only_arrived);

  std::string path_;
  std::string display_name_;
  int fd_ = -1;
  bool owned_ = false;
  bool ended_ = false;
  std::optional<std::uint64_t> size_;
};

// Reads all of an input. Throws InputError when the file cannot be read.
[[nodiscard]] TextInput read_input(const std::string& path);

}  // namespace posec
