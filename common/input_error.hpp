#pragma once
// The one exception type for bad input, shared by every layer (common/ sits below
// geometry/: header only, no dependencies). `line` is the deck line that made the bad item
// (0 when unknown); io/ prefixes the deck file name, so messages read
// "deck.lua:12: hole 'tunnel' lies outside the domain".
#include <stdexcept>
#include <string>

namespace nmmkit {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, int line = 0)
      : std::runtime_error(message), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

}  // namespace nmmkit
