#pragma once
// A tiny JSON builder for summary.json: build a tree, dump() it. Write-only on purpose
// (nothing here reads JSON). Objects keep insertion order so the file reads in the order
// it was built. Scalars are rendered to JSON text when they are made, so the tree holds
// only text and children.
//
//   Json s = Json::object();
//   s.set("version", "0.1.0").set("counts", Json::object().set("covers", 1204));
//   s.set("timings", Json::array().push(0.25).push(1e-3));
//   std::string text = s.dump();
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace nmmkit::io {

class Json {
 public:
  Json() : text_("null") {}  // null
  Json(std::nullptr_t) : Json() {}
  Json(bool b) : text_(b ? "true" : "false") {}
  /// Shortest text that reads back as the same double. NaN and infinities, which JSON
  /// cannot represent, become null (as JavaScript's JSON.stringify does).
  Json(double x);
  /// Integers keep every digit (a dof count is not rounded through a double).
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T n) : text_(std::to_string(n)) {}
  /// Escaped as JSON requires: quotes, backslashes and control characters (newlines,
  /// tabs, ...). Other bytes pass through, so UTF-8 text stays readable.
  Json(std::string_view s);
  Json(const char* s) : Json(std::string_view(s)) {}
  Json(const std::string& s) : Json(std::string_view(s)) {}

  static Json object();
  static Json array();
  /// A value given as JSON text (from an earlier dump(), as a checkpoint keeps it);
  /// written as it is.
  static Json raw(std::string text);

  /// Object member; setting an existing key replaces its value in place (it keeps its
  /// position; the key search is linear, summary objects are small). Throws
  /// std::logic_error if this is not an object. Returns *this.
  Json& set(std::string key, Json value);
  /// Array element. Throws std::logic_error if this is not an array. Returns *this.
  Json& push(Json value);

  bool is_object() const { return kind_ == Kind::object; }
  bool is_array() const { return kind_ == Kind::array; }
  /// Members of an object or elements of an array; 0 for a scalar.
  std::size_t size() const { return items_.size(); }

  /// JSON text. indent > 0: one member per line, nested `indent` spaces deeper;
  /// indent <= 0: everything on one line without spaces. No trailing newline.
  std::string dump(int indent = 2) const;

 private:
  enum class Kind { scalar, object, array };
  explicit Json(Kind kind) : kind_(kind) {}
  void dump_to(std::string& out, int indent, int depth) const;

  Kind kind_ = Kind::scalar;
  std::string text_;                // a scalar's JSON text
  std::vector<std::string> keys_;   // an object's keys, already escaped and quoted
  std::vector<Json> items_;         // an object's values (parallel to keys_) or an array's
};

}  // namespace nmmkit::io
