#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace legtune {

/// Writes `content` to `path` so that a reader sees either the old file or the whole new one:
/// write a temporary file beside it, flush it to disk, then rename over the target. On any failure
/// the temporary is removed, the target is untouched, and an Error naming the path is thrown.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// The same guarantee for a writer that creates the file itself (a library such as matio that
/// takes a file name): `write` is given the hidden temporary's path and must create it there;
/// this then flushes it to disk and renames it over `path`. A read-only or non-regular target is
/// refused before `write` runs; if `write` throws, the temporary is removed and the exception
/// passes on, with the target untouched.
void replace_file_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write);

/// One file of a directory written by write_directory_atomically.
struct DirectoryFile {
  std::string name;  ///< a plain file name, no '/'
  std::string_view content;
};

/// Writes a directory of files so that a reader of `dir` sees either the old directory or the
/// whole new one, never a mix: the files are written and flushed into a hidden temporary
/// directory beside `dir`, which then takes its place in one rename (an atomic exchange with the
/// old directory, which is removed afterwards). An existing `dir` is replaced only if it holds
/// nothing but files named in `replaceable` (and their temporaries): anything else is refused, so
/// a wrong --out never deletes a user's folder. Throws Error naming the path; on any failure the
/// old directory is untouched.
void write_directory_atomically(const std::filesystem::path& dir,
                                const std::vector<DirectoryFile>& files,
                                const std::vector<std::string>& replaceable);

/// What a file is expected to be, for the one reader of files (what it is called in messages and
/// the most bytes it may have). Each loader names its own kind beside its parser.
struct FileKind {
  std::string_view name = "file";
  std::size_t max_bytes = std::size_t{256} << 20;
};

/// Reads a whole file that a user handed us. Only a regular file (or a link to one) is read: a
/// directory, FIFO, socket or device (/dev/zero) is refused before a byte is read, without
/// blocking, and so is a file larger than `kind.max_bytes`. Throws Error naming the path, the kind
/// and what is wrong.
std::string read_file(const std::filesystem::path& path, const FileKind& kind = {});

/// A directory opened once; its files are read through that handle (openat), so files read one
/// after the other come from the same directory even if write_directory_atomically replaces it
/// meanwhile: never model.bin of one export and manifest.json of the next. After a replacement
/// the old directory's files are removed, so a read may then fail: replaced() tells the caller
/// to open the directory again.
class DirectoryHandle {
 public:
  /// Throws Error naming the directory when it cannot be opened (or is not a directory).
  explicit DirectoryHandle(std::filesystem::path dir);
  ~DirectoryHandle();
  DirectoryHandle(const DirectoryHandle&) = delete;
  DirectoryHandle& operator=(const DirectoryHandle&) = delete;

  /// read_file of the file `name` (a plain name) in the directory.
  std::string read(std::string_view name, const FileKind& kind = {}) const;
  bool has(std::string_view name) const;
  /// true when the path now names another directory than the one held.
  bool replaced() const;
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
};

/// Throws Error unless `path` is a regular file of at most `kind.max_bytes` bytes (for readers
/// that open the file themselves, such as matio). Returns its size.
std::size_t require_regular_file(const std::filesystem::path& path, const FileKind& kind);

/// Temporaries of write_file_atomically are named ".<target name>.tmp-<pid>-<random>": hidden,
/// never the name a loader opens. This removes those beside `path` whose writing process no
/// longer runs (left by a killed writer); a live writer's temporary is kept.
void remove_stale_temporaries(const std::filesystem::path& path);

}  // namespace legtune
