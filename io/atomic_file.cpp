#include "io/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace nmmkit::io {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const char* what, const fs::path& path, int err) {
  throw std::runtime_error(
      fmt::format("cannot {} '{}': {}", what, path.string(), std::strerror(err)));
}

// Renames `temp` onto `path`, removing `temp` if that fails so no litter is left behind.
void rename_into_place(const fs::path& temp, const fs::path& path) {
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error(
        fmt::format("cannot rename '{}' to '{}': {}", temp.string(), path.string(), ec.message()));
  }
}

}  // namespace

fs::path temp_path_for(const fs::path& target) {
  fs::path temp = target;
  temp += fmt::format(".tmp-{}", static_cast<long>(::getpid()));
  return temp;
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  AtomicOutputFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

AtomicOutputFile::AtomicOutputFile(fs::path path)
    : path_(std::move(path)), temp_(temp_path_for(path_)) {
  errno = 0;
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) fail("create", temp_, errno != 0 ? errno : EIO);
}

AtomicOutputFile::AtomicOutputFile(AtomicOutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_(std::move(other.temp_)),
      out_(std::move(other.out_)),
      committed_(other.committed_) {
  // The moved-from object must not remove the temporary that now belongs to us.
  other.committed_ = true;
}

AtomicOutputFile::~AtomicOutputFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;  // a destructor must not throw; at worst a .tmp-<pid> remains
  fs::remove(temp_, ignored);
}

void AtomicOutputFile::commit() {
  if (committed_) throw std::logic_error("AtomicOutputFile::commit called twice: " + path_.string());
  committed_ = true;  // from here on the temporary is either renamed or removed below
  out_.flush();
  out_.close();
  if (out_.fail()) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    // iostreams do not keep errno; name the likely cause without pretending to know it.
    throw std::runtime_error(
        fmt::format("cannot write '{}' (disk full or I/O error)", temp_.string()));
  }
  rename_into_place(temp_, path_);
}

}  // namespace nmmkit::io
