#pragma once
// history.csv: one row per step, header `time,<name>,...`, every value written with
// enough digits (17 significant) that strtod gives back the very same double.
// Rows are streamed to a temporary file; the file appears under its name on commit(),
// so an interrupted run leaves no truncated history behind.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace nmmkit::io {

class HistoryCsv {
 public:
  /// Creates the temporary file and writes the header. Names containing a comma, quote
  /// or line break are quoted as RFC 4180 says.
  HistoryCsv(std::filesystem::path path, std::vector<std::string> names);

  /// One row; throws std::invalid_argument unless values.size() == names.size(), and
  /// std::logic_error after commit().
  void append(double time, const std::vector<double>& values);
  /// Renames the file into place (see AtomicOutputFile::commit).
  void commit();

  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return rows_; }

  /// Checkpoints: the rows written so far, as text (after the header line), and rows
  /// appended from such a text (a restart continues the history where it stood).
  std::string rows_text();
  void append_rows(const std::string& text, std::size_t rows);

 private:
  std::vector<std::string> names_;
  AtomicOutputFile file_;
  std::string line_;  // reused row buffer: no allocation per step once it has grown
  std::size_t rows_ = 0;
  std::size_t header_bytes_ = 0;
};

}  // namespace nmmkit::io
