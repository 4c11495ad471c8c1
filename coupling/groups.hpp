#pragma once
// range.group(name) answered at a site by evaluating the group's own range there.
#include <string>

#include "coupling/range.hpp"
#include "coupling/scene.hpp"
#include "common/input_error.hpp"

namespace nmmkit::coupling {

class GroupResolver {
 public:
  explicit GroupResolver(const Scene& scene) : scene_(scene) {}
  Range::GroupTest at(const Vec2& p) const {
    return [this, p](const std::string& name) { return contains(name, p, 0); };
  }

 private:
  const Scene& scene_;
  bool contains(const std::string& name, const Vec2& p, int depth) const {
    for (const auto& g : scene_.groups) {
      if (g.name != name) continue;
      if (depth > 32) throw InputError("group '" + name + "' refers to itself", g.line);
      return g.range.contains(p, [&](const std::string& n) { return contains(n, p, depth + 1); });
    }
    return false;  // the deck checked that every group referred to exists
  }
};

}  // namespace nmmkit::coupling
