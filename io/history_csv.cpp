#include "io/history_csv.hpp"

#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include <iterator>
#include <stdexcept>
#include <utility>

namespace nmmkit::io {

namespace {

// RFC 4180: a field with a comma, quote or line break is quoted, inner quotes doubled.
void append_field(std::string& line, const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) {
    line += field;
    return;
  }
  line += '"';
  for (char c : field) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

// 17 significant digits always round-trip an IEEE double through strtod.
void append_number(std::string& line, double value) {
  fmt::format_to(std::back_inserter(line), "{:.17g}", value);
}

}  // namespace

HistoryCsv::HistoryCsv(std::filesystem::path path, std::vector<std::string> names)
    : names_(std::move(names)), file_(std::move(path)) {
  line_ = "time";
  for (const std::string& name : names_) {
    line_ += ',';
    append_field(line_, name);
  }
  line_ += '\n';
  file_.stream() << line_;
  header_bytes_ = line_.size();
}

std::string HistoryCsv::rows_text() {
  if (file_.committed()) throw std::logic_error("HistoryCsv::rows_text after commit: " + file_.path().string());
  file_.stream().flush();
  std::ifstream in(file_.temp_path(), std::ios::binary);
  in.seekg(static_cast<std::streamoff>(header_bytes_));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw std::runtime_error("cannot read back " + file_.temp_path().string());
  return text;
}

void HistoryCsv::append_rows(const std::string& text, std::size_t rows) {
  if (file_.committed()) throw std::logic_error("HistoryCsv::append_rows after commit: " + file_.path().string());
  file_.stream() << text;
  rows_ += rows;
}

void HistoryCsv::append(double time, const std::vector<double>& values) {
  if (file_.committed())
    throw std::logic_error("HistoryCsv::append after commit: " + file_.path().string());
  if (values.size() != names_.size())
    throw std::invalid_argument(fmt::format("history row at time {} has {} values, expected {}",
                                            time, values.size(), names_.size()));
  line_.clear();
  append_number(line_, time);
  for (double v : values) {
    line_ += ',';
    append_number(line_, v);
  }
  line_ += '\n';
  file_.stream() << line_;
  ++rows_;
}

void HistoryCsv::commit() { file_.commit(); }

}  // namespace nmmkit::io
