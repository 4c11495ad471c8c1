#include "io/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace nmmkit::io {

namespace {

std::string quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        // Every other control character (U+0000..U+001F) must be a \u escape.
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  out += '"';
  return out;
}

void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(depth), ' ');
}

}  // namespace

// fmt's "{}" prints the shortest digits that read back as exactly this double (and
// "1e-300", not a 300-digit fraction); its output is always a valid JSON number.
Json::Json(double x) : text_(std::isfinite(x) ? fmt::format("{}", x) : "null") {}

Json::Json(std::string_view s) : text_(quoted(s)) {}

Json Json::object() { return Json(Kind::object); }
Json Json::array() { return Json(Kind::array); }

Json Json::raw(std::string text) {
  Json j;
  j.text_ = std::move(text);
  return j;
}

Json& Json::set(std::string key, Json value) {
  if (kind_ != Kind::object) throw std::logic_error("Json::set on a value that is not an object");
  std::string k = quoted(key);
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == k) {
      items_[i] = std::move(value);
      return *this;
    }
  keys_.push_back(std::move(k));
  items_.push_back(std::move(value));
  return *this;
}

Json& Json::push(Json value) {
  if (kind_ != Kind::array) throw std::logic_error("Json::push on a value that is not an array");
  items_.push_back(std::move(value));
  return *this;
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  if (kind_ == Kind::scalar) {
    out += text_;
    return;
  }
  const bool object = kind_ == Kind::object;
  out += object ? '{' : '[';
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (i > 0) out += ',';
    newline(out, indent, depth + 1);
    if (object) {
      out += keys_[i];
      out += indent > 0 ? ": " : ":";
    }
    items_[i].dump_to(out, indent, depth + 1);
  }
  if (!items_.empty()) newline(out, indent, depth);
  out += object ? '}' : ']';
}

}  // namespace nmmkit::io
