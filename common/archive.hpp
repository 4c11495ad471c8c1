#pragma once
// A binary archive for checkpoints: values appended to a byte string in the order they
// are written and read back in the same order. No conversion: a checkpoint is read by the
// build that wrote it (io/checkpoint.hpp checks the format version and the layout of the
// structs written as raw bytes), so doubles come back as the very same bits.
//
// Sections carry a tag, so a reader that is out of step with the writer (a damaged or
// truncated file) stops with the section's name instead of reading garbage.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace nmmkit {

/// Types written as their bytes: arithmetic and enum values, and plain structs of them
/// (Eigen's fixed-size vectors and matrices are arrays of doubles).
template <class T>
constexpr bool kRawArchivable = std::is_trivially_destructible_v<T> && std::is_standard_layout_v<T>;

class ArchiveWriter {
 public:
  template <class T, std::enable_if_t<kRawArchivable<T>, int> = 0>
  void put(const T& v) {
    raw(&v, sizeof(T));
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if constexpr (kRawArchivable<T> && !std::is_same_v<T, bool>) {
      raw(v.data(), v.size() * sizeof(T));
    } else {
      for (const auto& x : v) put(x);
    }
  }
  void put(const Eigen::VectorXd& v) {
    put(static_cast<std::uint64_t>(v.size()));
    raw(v.data(), static_cast<size_t>(v.size()) * sizeof(double));
  }
  template <class K, class V>
  void put(const std::map<K, V>& m) {
    put(static_cast<std::uint64_t>(m.size()));
    for (const auto& [k, v] : m) put(k), put(v);
  }
  /// Starts a section: the reader checks the tag.
  void section(std::string_view tag) { put(std::string(tag)); }

  const std::string& bytes() const { return out_; }

 private:
  void raw(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

class ArchiveReader {
 public:
  /// Reads `bytes` (kept by reference: it must outlive the reader).
  explicit ArchiveReader(std::string_view bytes) : in_(bytes) {}

  template <class T, std::enable_if_t<kRawArchivable<T>, int> = 0>
  void get(T& v) {
    raw(&v, sizeof(T));
  }
  void get(std::string& s) {
    s.resize(count(1));
    raw(s.data(), s.size());
  }
  template <class T>
  void get(std::vector<T>& v) {
    if constexpr (kRawArchivable<T> && !std::is_same_v<T, bool>) {
      v.resize(count(sizeof(T)));
      raw(v.data(), v.size() * sizeof(T));
    } else {
      v.resize(count(1));
      for (auto& x : v) get(x);
    }
  }
  void get(Eigen::VectorXd& v) {
    v.resize(static_cast<Eigen::Index>(count(sizeof(double))));
    raw(v.data(), static_cast<size_t>(v.size()) * sizeof(double));
  }
  template <class K, class V>
  void get(std::map<K, V>& m) {
    m.clear();
    const size_t n = count(1);
    for (size_t i = 0; i < n; ++i) {
      K k;
      V v;
      get(k), get(v);
      m.emplace(std::move(k), std::move(v));
    }
  }
  template <class T>
  T take() {
    T v{};
    get(v);
    return v;
  }
  /// Throws std::runtime_error unless the next item is section `tag`.
  void section(std::string_view tag) {
    const size_t at = pos_;
    std::string got;
    try {
      get(got);
    } catch (const std::runtime_error&) {
      got.clear();
    }
    if (got != tag)
      throw std::runtime_error("checkpoint damaged: section '" + std::string(tag) + "' expected at byte " +
                               std::to_string(at));
  }
  bool at_end() const { return pos_ == in_.size(); }
  size_t position() const { return pos_; }  // bytes read so far

 private:
  /// A stored element count, checked against the bytes left (each element at least
  /// `min_bytes`), so a damaged count cannot ask for terabytes.
  size_t count(size_t min_bytes) {
    std::uint64_t n = 0;
    raw(&n, sizeof n);
    if (n > (in_.size() - pos_) / std::max<size_t>(min_bytes, 1))
      throw std::runtime_error("checkpoint damaged: a count of " + std::to_string(n) + " at byte " +
                               std::to_string(pos_) + " runs past its end");
    return static_cast<size_t>(n);
  }
  void raw(void* p, size_t n) {
    if (n > in_.size() - pos_)
      throw std::runtime_error("checkpoint damaged: it ends at byte " + std::to_string(in_.size()) +
                               ", reading " + std::to_string(n) + " bytes at " + std::to_string(pos_));
    if (n > 0) std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  std::string_view in_;
  size_t pos_ = 0;
};

}  // namespace nmmkit
