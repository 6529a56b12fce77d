// Outputs that appear whole or not at all: a temporary file in the target's folder, then rename(2).
// Targets that are not regular files (a terminal, /dev/null, a pipe) are written directly, since
// renaming over them would replace the device instead of writing to it.
#include "posec/formats/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "posec/base/error.hpp"

namespace posec {

namespace {
constexpr std::size_t kBufferSize = 1 << 20;

// Temporary files in flight, for the signal handler: fixed slots, so that the handler only reads
// memory and calls unlink(2), both safe in a handler.
constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax];
};
Slot g_slots[kSlots];

int register_temp(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.load() || !g_slots[i].used.compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    return i;
  }
  return -1;  // more outputs at once than slots: still removed on every normal path
}

void unregister_temp(int slot) {
  if (slot >= 0) g_slots[slot].used.store(false);
}

extern "C" void remove_temporaries_and_die(int signal) {
  for (Slot& slot : g_slots) {
    if (slot.used.load()) ::unlink(slot.path);
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw InputError(in_file(path, what + ": " + std::strerror(error)));
}
}  // namespace

void remove_temporaries_on_interrupt() {
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(s, remove_temporaries_and_die);
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  buffer_.reserve(kBufferSize);
  if (path_ == "-") {
    to_stdout_ = true;
    file_ = stdout;
    return;
  }
  struct stat target {};
  if (::stat(path_.c_str(), &target) == 0 && !S_ISREG(target.st_mode)) {
    if (S_ISDIR(target.st_mode)) throw InputError(in_file(path_, "is a folder, not a file"));
    direct_ = true;
    file_ = std::fopen(path_.c_str(), "wb");
    if (file_ == nullptr) fail(path_, "cannot open output", errno);
    return;
  }
  std::string pattern = folder_of(path_) + "/." + base_of(path_) + ".posec-XXXXXX";
  const int fd = mkstemp(pattern.data());
  if (fd < 0) fail(path_, "cannot create output", errno);
  temp_path_ = pattern;
  slot_ = register_temp(temp_path_);
  // The mode a new file gets (0666 less the umask), as with any program that creates its output.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  file_ = fdopen(fd, "wb");
  if (file_ == nullptr) {
    const int error = errno;
    ::close(fd);
    std::remove(temp_path_.c_str());
    unregister_temp(slot_);
    fail(path_, "cannot create output", error);
  }
}

OutputFile::~OutputFile() {
  if (to_stdout_ || file_ == nullptr) return;
  std::fclose(file_);
  if (!direct_) {
    std::remove(temp_path_.c_str());
    unregister_temp(slot_);
  }
}

void OutputFile::flush_buffer() {
  if (buffer_.empty() || error_ != 0) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) error_ = errno != 0 ? errno : EIO;
  buffer_.clear();
}

void OutputFile::write(std::string_view bytes) {
  if (bytes.size() >= kBufferSize) {
    // Large pieces (glTF buffers) go straight to the file: no second copy in memory.
    flush_buffer();
    if (error_ == 0 && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
      error_ = errno != 0 ? errno : EIO;
    }
    return;
  }
  buffer_.append(bytes);
  if (buffer_.size() >= kBufferSize) flush_buffer();
}

void OutputFile::commit() {
  flush_buffer();
  if (error_ == 0 && std::fflush(file_) != 0) error_ = errno != 0 ? errno : EIO;
  const std::string shown = to_stdout_ ? "<stdout>" : path_;
  if (to_stdout_) {
    if (error_ != 0) fail(shown, "write failed", error_);
    return;
  }
  // No fsync, as compilers and linkers do none: the rename guards against a failed run, and making
  // each output durable against a power loss would cost a disk flush per file in a batch of
  // thousands (45 ms for a 63 MB GLB here). Write errors still surface at fflush and fclose.
  if (std::fclose(file_) != 0 && error_ == 0) error_ = errno != 0 ? errno : EIO;
  file_ = nullptr;
  if (direct_) {
    if (error_ != 0) fail(shown, "write failed", error_);
    return;
  }
  if (error_ != 0) {
    std::remove(temp_path_.c_str());
    unregister_temp(slot_);
    fail(shown, "write failed", error_);
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    std::remove(temp_path_.c_str());
    unregister_temp(slot_);
    fail(shown, "cannot move output into place", error);
  }
  unregister_temp(slot_);
}

bool same_file(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return false;
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace posec
