// An output written completely or not at all: into a temporary file beside the target, renamed over
// it by commit(); abandoned (and removed) if destroyed before. "-" writes to standard output.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace posec {

class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view bytes);
  // Flushes, closes and renames into place. Throws InputError on any write failure.
  void commit();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void flush_buffer();

  std::string path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
  bool to_stdout_ = false;
  bool direct_ = false;  // not a regular file (a device, a pipe): written in place
  int error_ = 0;        // errno of the first failed write
  int slot_ = -1;        // in the interrupt cleanup's table
  std::string buffer_;
};

// Makes SIGINT, SIGTERM, SIGHUP and SIGPIPE remove the temporary files of outputs in progress before
// the process ends as the signal says. For programs (the posec tool calls it); a library leaves
// signals alone unless asked.
void remove_temporaries_on_interrupt();

// True when both paths name the same existing file.
[[nodiscard]] bool same_file(const std::string& a, const std::string& b);

}  // namespace posec
