#pragma once
// All-or-nothing output files. Every file a run writes goes first to a temporary name in
// the same folder and is renamed onto its final name only once it is complete: rename()
// within one file system replaces the target atomically, so a run that is interrupted
// (Ctrl-C, a thrown error, a crash) never leaves a truncated file under the final name,
// and a reader (ParaView polling the .pvd) sees either the old or the new version.
//
// This guards against the process stopping, not against power loss: nothing is fsync'ed.
#include <filesystem>
#include <fstream>
#include <string_view>

namespace nmmkit::io {

/// The temporary name used for `target`: "<name>.tmp-<pid>" in the same folder (same
/// folder, so the final rename never crosses file systems; the pid, so two runs writing
/// into one folder do not clobber each other's half-written files).
std::filesystem::path temp_path_for(const std::filesystem::path& target);

/// Writes `content` to `path` atomically (temp file, flush, rename). Throws
/// std::runtime_error naming the file when it cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A file streamed into piece by piece that appears under its final name only on
/// commit(). Destroyed without commit() (an exception unwound past it), it removes its
/// temporary file and leaves whatever was under the final name untouched.
class AtomicOutputFile {
 public:
  /// Opens (truncates) the temporary file; throws std::runtime_error if it cannot.
  explicit AtomicOutputFile(std::filesystem::path path);
  ~AtomicOutputFile();
  AtomicOutputFile(AtomicOutputFile&& other) noexcept;
  AtomicOutputFile& operator=(AtomicOutputFile&&) = delete;
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// Where to write. Using it after commit() is a logic error (nothing would reach disk).
  std::ostream& stream() { return out_; }
  /// Flushes, closes and renames onto the final name; throws std::runtime_error if any
  /// write failed (disk full) or the rename fails, and then removes the temporary.
  /// Calling it twice throws std::logic_error.
  void commit();

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  bool committed() const { return committed_; }

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace nmmkit::io
