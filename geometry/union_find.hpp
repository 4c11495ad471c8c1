#pragma once
// Union-find on indices 0..n-1 with path halving. The lower root wins a union, so a set's
// root is its lowest member: find() gives a deterministic representative, and label()
// numbers the groups in the order of their lowest index. Used for cover stars and blocks
// (geometry/cut) and for particle groups after fracture (pnmm/topology).
#include <numeric>
#include <vector>

#include "geometry/types.hpp"

namespace nmmkit::geometry {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), Id{0}); }
  Id find(Id x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(Id x, Id y) {
    x = find(x);
    y = find(y);
    if (x < y) {
      parent_[y] = x;
    } else if (y < x) {
      parent_[x] = y;
    }
  }
  /// Group of every index, 0..k-1 in the order of each group's lowest index; returns k.
  Id label(std::vector<Id>& group) {
    const Id n = static_cast<Id>(parent_.size());
    group.assign(static_cast<std::size_t>(n), -1);
    Id k = 0;
    for (Id i = 0; i < n; ++i) {
      const Id r = find(i);
      group[i] = group[r] >= 0 ? group[r] : (group[r] = k++);
    }
    return k;
  }

 private:
  std::vector<Id> parent_;
};

}  // namespace nmmkit::geometry
