#include "legtune/core/atomic_file.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <charconv>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "legtune/core/error.hpp"

namespace legtune {
namespace {

std::string temporary_prefix(const std::filesystem::path& path) {
  std::string prefix = path.filename().string();
  prefix.insert(prefix.begin(), '.');  // (not "." + name: GCC 12 warns falsely, -Wrestrict)
  prefix += ".tmp-";
  return prefix;
}

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  std::random_device rd;
  auto name = temporary_prefix(path) + std::to_string(::getpid()) + "-" + std::to_string(rd());
  return path.parent_path() / name;
}

/// The writer's pid from a temporary's name ("<prefix><pid>-<random>"), 0 if it does not parse.
pid_t writer_of(std::string_view name, std::string_view prefix) {
  if (!name.starts_with(prefix)) return 0;
  name.remove_prefix(prefix.size());
  pid_t pid = 0;
  const auto [end, ec] = std::from_chars(name.data(), name.data() + name.size(), pid);
  if (ec != std::errc{} || end == name.data() + name.size() || *end != '-' || pid <= 0) return 0;
  return pid;
}

bool process_gone(pid_t pid) {
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void fail_read(const std::filesystem::path& path, const FileKind& kind,
                            const std::string& what) {
  throw Error(path.string() + ": cannot read " + std::string(kind.name) + ": " + what);
}

void require_regular(const std::filesystem::path& path, const FileKind& kind,
                     const struct stat& st) {
  if (!S_ISREG(st.st_mode)) {
    fail_read(path, kind,
              std::string("it is ") + file_type_name(st.st_mode) + ", expected a regular file");
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kind.max_bytes) {
    fail_read(path, kind,
              "size = " + std::to_string(st.st_size) + " bytes is outside [0, " +
                  std::to_string(kind.max_bytes) + "] (the limit for a " +
                  std::string(kind.name) + ")");
  }
}

[[noreturn]] void fail(const std::filesystem::path& path, const char* what, int err) {
  throw Error(path.string() + ": cannot write file (" + what + ": " + std::strerror(err) + ")");
}

}  // namespace

namespace {

/// The permission bits a replacement keeps. A read-only target stays read-only: replacing it
/// through a rename would silently undo the protection, so it is refused; a writable target keeps
/// its permissions.
mode_t replaceable_target_mode(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0644;
  const mode_t mode = st.st_mode & 07777;
  if (!S_ISREG(st.st_mode)) {
    throw Error(path.string() + ": cannot write file: it is " + file_type_name(st.st_mode) +
                ", expected a regular file or nothing");
  }
  // The permission bits, not access(2): root may write anything, but a file its owner made
  // read-only is meant to stay as it is.
  if ((mode & 0222) == 0) {
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
    throw Error(path.string() + ": cannot write file: it is read-only (mode " + octal +
                "); make it writable first if it is meant to change");
  }
  return mode;
}

void write_new_file(const std::filesystem::path& file, std::string_view content,
                    const std::filesystem::path& named, bool flush);

}  // namespace

void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write) {
  const mode_t mode = replaceable_target_mode(path);
  remove_stale_temporaries(path);
  const auto tmp = temporary_beside(path);
  try {
    write(tmp);
    if (::chmod(tmp.c_str(), mode) != 0) fail(path, "chmod", errno);
    // Flushed to disk before the rename, so a crash leaves the old file or the whole new one.
    const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "reopen", errno);
    if (::fsync(fd) != 0) {
      const int err = errno;
      ::close(fd);
      fail(path, "sync", err);
    }
    ::close(fd);
    if (::rename(tmp.c_str(), path.c_str()) != 0) fail(path, "rename", errno);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  // Errors name the target, not its hidden temporary; the flush is replace_file_atomically's.
  replace_file_atomically(
      path, [&](const std::filesystem::path& tmp) { write_new_file(tmp, content, path, false); });
}

void remove_stale_temporaries(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  // Also the visible "<name>.tmp-" form that earlier versions of this writer used.
  const std::string prefixes[2] = {temporary_prefix(path), path.filename().string() + ".tmp-"};
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const std::string& prefix : prefixes) {
      const pid_t pid = writer_of(name, prefix);
      if (pid != 0 && process_gone(pid)) {
        std::error_code ignored;  // best effort: a temporary that cannot go is still invisible
        std::filesystem::remove_all(entry.path(), ignored);
      }
    }
  }
}

namespace {

/// Writes one new file (it must not exist), flushed to disk if `flush`; errors name `named`.
void write_new_file(const std::filesystem::path& file, std::string_view content,
                    const std::filesystem::path& named, bool flush) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(named, "open", errno);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail(named, "write", err);
    }
    written += static_cast<std::size_t>(n);
  }
  if (flush && ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail(named, "sync", err);
  }
  if (::close(fd) != 0) fail(named, "close", errno);
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the data files themselves are already on disk
  ::fsync(fd);
  ::close(fd);
}

bool is_replaceable_entry(const std::string& name, const std::vector<std::string>& replaceable) {
  for (const std::string& r : replaceable) {
    if (name == r || name.starts_with(r + ".tmp-") || name.starts_with(temporary_prefix(r)))
      return true;
  }
  return false;
}

/// Throws unless `dir` is absent, or a directory holding only replaceable entries.
bool require_replaceable_directory(const std::filesystem::path& dir,
                                   const std::vector<std::string>& replaceable) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return false;  // absent: a plain rename will do
  if (!S_ISDIR(st.st_mode)) {
    throw Error(dir.string() + ": cannot write the directory: it is " +
                (S_ISLNK(st.st_mode) ? std::string("a symbolic link") : file_type_name(st.st_mode)) +
                ", expected a directory or nothing");
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!is_replaceable_entry(name, replaceable)) {
      throw Error(dir.string() + ": cannot replace the directory: it holds '" + name +
                  "', which this program did not write (expected only the files it writes); "
                  "choose an empty or new directory");
    }
  }
  return true;
}

}  // namespace

void write_directory_atomically(const std::filesystem::path& dir_in,
                                const std::vector<DirectoryFile>& files,
                                const std::vector<std::string>& replaceable) {
  std::filesystem::path dir = dir_in.lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "pkg/" names the directory "pkg"
  if (dir.empty() || dir.filename() == "." || dir.filename() == "..")
    throw Error(dir_in.string() + ": cannot write the directory: give it a name");
  const bool exists = require_replaceable_directory(dir, replaceable);
  const std::filesystem::path parent = dir.parent_path().empty() ? "." : dir.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw Error(parent.string() + ": cannot create the directory: " + ec.message());
  remove_stale_temporaries(dir);

  const std::filesystem::path staging = temporary_beside(dir);
  if (::mkdir(staging.c_str(), 0755) != 0) fail(staging, "mkdir", errno);
  try {
    for (const DirectoryFile& f : files) {
      write_new_file(staging / f.name, f.content, dir / f.name, true);
    }
    sync_directory(staging);
    if (!exists) {
      if (::rename(staging.c_str(), dir.c_str()) != 0) fail(dir, "rename", errno);
    } else if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) !=
               0) {
      // A file system without RENAME_EXCHANGE: move the old one aside first. A reader may then
      // briefly find no directory, but never a mixed one.
      if (errno != EINVAL && errno != ENOSYS) fail(dir, "rename", errno);
      const std::filesystem::path old = temporary_beside(dir);
      if (::rename(dir.c_str(), old.c_str()) != 0) fail(dir, "rename", errno);
      if (::rename(staging.c_str(), dir.c_str()) != 0) {
        const int err = errno;
        ::rename(old.c_str(), dir.c_str());
        fail(dir, "rename", err);
      }
      std::filesystem::remove_all(old, ec);
    }
  } catch (...) {
    std::filesystem::remove_all(staging, ec);
    throw;
  }
  std::filesystem::remove_all(staging, ec);  // after an exchange: the old directory
  sync_directory(parent);
}

std::size_t require_regular_file(const std::filesystem::path& path, const FileKind& kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail_read(path, kind, std::strerror(errno));
  require_regular(path, kind, st);
  return static_cast<std::size_t>(st.st_size);
}

namespace {

/// Reads the open file `fd` (named `path` in messages) as read_file does; closes it.
std::string read_open_file(int fd, const std::filesystem::path& path, const FileKind& kind) {
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail_read(path, kind, std::strerror(errno));
  require_regular(path, kind, st);
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      // The file may have grown since fstat: read on, within the limit.
      if (text.size() > kind.max_bytes) break;
      text.resize(std::min(kind.max_bytes + 1, std::max<std::size_t>(4096, 2 * text.size())));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail_read(path, kind, std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > kind.max_bytes) {
    fail_read(path, kind,
              "size grew past " + std::to_string(kind.max_bytes) + " bytes while reading (the " +
                  "limit for a " + std::string(kind.name) + ")");
  }
  text.resize(got);
  return text;
}

// O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused by fstat after.
constexpr int kReadFlags = O_RDONLY | O_NONBLOCK | O_CLOEXEC;

}  // namespace

std::string read_file(const std::filesystem::path& path, const FileKind& kind) {
  const int fd = ::open(path.c_str(), kReadFlags);
  if (fd < 0) fail_read(path, kind, std::strerror(errno));
  return read_open_file(fd, path, kind);
}

DirectoryHandle::DirectoryHandle(std::filesystem::path dir) : dir_(std::move(dir)) {
  // O_PATH: a handle to name files by, which needs no read permission on the directory itself.
  fd_ = ::open(dir_.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw Error(dir_.string() + ": cannot open the directory: " + std::strerror(errno));
}

DirectoryHandle::~DirectoryHandle() {
  ::close(fd_);
}

bool DirectoryHandle::has(std::string_view name) const {
  return ::faccessat(fd_, std::string(name).c_str(), F_OK, 0) == 0;
}

std::string DirectoryHandle::read(std::string_view name, const FileKind& kind) const {
  const std::filesystem::path path = dir_ / name;
  const int fd = ::openat(fd_, std::string(name).c_str(), kReadFlags);
  if (fd < 0) fail_read(path, kind, std::strerror(errno));
  return read_open_file(fd, path, kind);
}

bool DirectoryHandle::replaced() const {
  struct stat now {}, held {};
  if (::fstat(fd_, &held) != 0) return true;
  if (::stat(dir_.c_str(), &now) != 0) return true;
  return now.st_ino != held.st_ino || now.st_dev != held.st_dev;
}

}  // namespace legtune
