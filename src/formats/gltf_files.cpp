// External buffer files of a glTF, read safely (gltf_input.hpp: read_buffer_file), and the
// replaceable reader the glTF reader reads them through.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "formats/gltf_input.hpp"

namespace posec::gltf_input {

namespace {

BufferFileReader g_reader = nullptr;

std::string error_text(int error) { return std::strerror(error); }

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

const char* kind(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string real_path(const std::string& path, int& error) {
  std::unique_ptr<char, decltype(&std::free)> resolved(::realpath(path.c_str(), nullptr), &std::free);
  if (!resolved) {
    error = errno;
    return {};
  }
  error = 0;
  return resolved.get();
}

}  // namespace

std::optional<std::string> read_buffer_file(const std::string& folder, const std::string& name, std::size_t length,
                                            std::vector<unsigned char>& out) {
  int error = 0;
  const std::string real_folder = real_path(folder, error);
  if (real_folder.empty()) return "cannot resolve the folder \"" + folder + "\": " + error_text(error);
  const std::string resolved = real_path(real_folder + "/" + name, error);
  if (resolved.empty()) return "cannot open \"" + name + "\" in \"" + folder + "\": " + error_text(error);
  const std::string prefix = real_folder == "/" ? real_folder : real_folder + "/";
  if (!resolved.starts_with(prefix) || resolved.size() == prefix.size()) {
    return "\"" + name + "\" resolves to " + resolved + ", outside the glTF file's folder " + real_folder +
           "; posec reads buffers only from inside it";
  }
  // The resolved path has no symlink left; O_NOFOLLOW refuses one put there since. O_NONBLOCK: a
  // FIFO opens at once (then fstat refuses it) instead of waiting for a writer.
  Fd file{::open(resolved.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_NOCTTY | O_CLOEXEC)};
  if (file.fd < 0) return "cannot open \"" + name + "\": " + error_text(errno);
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) return "cannot stat \"" + name + "\": " + error_text(errno);
  if (!S_ISREG(st.st_mode)) return "\"" + name + "\" is " + kind(st.st_mode) + ", not a regular file";
  if (static_cast<std::uintmax_t>(st.st_size) < length) {
    return "\"" + name + "\" has " + std::to_string(st.st_size) + " bytes, fewer than the buffer's byteLength " +
           std::to_string(length);
  }
  out.resize(length);
  std::size_t done = 0;
  while (done < length) {
    const ssize_t n = ::read(file.fd, out.data() + done, length - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "cannot read \"" + name + "\": " + error_text(errno);
    if (n == 0) {
      return "\"" + name + "\" ends after " + std::to_string(done) + " bytes, before the buffer's byteLength " +
             std::to_string(length);
    }
    done += static_cast<std::size_t>(n);
  }
  return std::nullopt;
}

void set_buffer_file_reader(BufferFileReader reader) { g_reader = reader; }

BufferFileReader buffer_file_reader() { return g_reader != nullptr ? g_reader : &read_buffer_file; }

}  // namespace posec::gltf_input
