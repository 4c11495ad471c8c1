#pragma once
// Writing decks to temporary files and loading them, for the deck tests.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/deck.hpp"

namespace nmmkit::test {

/// A temporary folder removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("nmmkit_deck_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// Writes `text` to `name` (folders created) and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// What a deck logged.
struct LogRecord {
  std::vector<std::pair<LogLevel, std::string>> lines;
  Logger logger() {
    return [this](LogLevel level, const std::string& s) { lines.emplace_back(level, s); };
  }
};

/// The smallest complete deck: a 10 m square with named edges, one material, a static
/// stage. Tests append their own lines after it (so their line numbers start at 6).
inline const char* kMinimalDeck =
    "geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}}, edges = "
    "{\"bottom\",\"right\",\"top\",\"left\"} }\n"
    "cover.mesh{ size = 1 }\n"
    "material.define(\"rock\", { E = 10e9, nu = 0.25, rho = 2500 })\n"
    "material.assign(range.all(), \"rock\")\n"
    "model.solve{ static = true }\n";

}  // namespace nmmkit::test
