// The end-of-deck checks: a deck may use a name before defining it (a material in
// material.assign, a group in range.group, ...), so names are resolved here, once the
// whole deck has run, each error naming the line that used the name.
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "io/deck.hpp"
#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"

namespace nmmkit::io::detail {

namespace {

struct Problem {
  int line;
  std::string text;
};

// "; did you mean 'x'?" or, with nothing close, the defined names (or how to define one).
std::string suggestion(const std::string& name, const std::vector<std::string>& defined,
                       const std::string& what, const std::string& define_with) {
  const std::string close = did_you_mean(name, defined);
  if (!close.empty()) return close;
  if (defined.empty()) return "; define one with " + define_with;
  return fmt::format("; the {} are {}", what, join(defined));
}

template <class Map>
std::vector<std::string> keys_of(const Map& m) {
  std::vector<std::string> k;
  for (const auto& [name, item] : m) k.push_back(name);
  return k;
}

// The names range.boundary may use: domain edges (named, or "edge<i>"), holes, joints,
// and the surfaces that excavations make.
std::vector<std::string> boundary_names(const geometry::DomainSpec& d, const std::vector<coupling::Stage>& stages) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < d.edge_names.size(); ++i) {
    const std::string n = d.edge_names[i].empty() ? "edge" + std::to_string(i) : d.edge_names[i];
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  for (const auto& h : d.holes) names.push_back(h.name);
  for (const auto& j : d.joints) names.push_back(j.name);
  for (const auto& st : stages)
    if (st.kind == coupling::Stage::Kind::Excavate) names.push_back(st.excavation.outline.name);
  return names;
}

void check_required(const Builder& b, int last_line, std::vector<Problem>& out) {
  const auto& s = b.scene;
  auto need = [&](bool present, const char* text) {
    if (!present) out.push_back({last_line, text});
  };
  need(s.domain.line != 0,
       "the deck has no geom.domain: add one, e.g. geom.domain{ polygon = "
       "{{0,0},{10,0},{10,10},{0,10}} }");
  need(s.cover.line != 0, "the deck has no cover.mesh: add one, e.g. cover.mesh{ size = 1.0 }");
  need(!s.materials.empty(),
       "the deck defines no material: add one, e.g. material.define(\"rock\", { E = 10e9, nu = "
       "0.25, rho = 2500 })");
  need(!s.material_assigns.empty(),
       "the deck assigns no material: add e.g. material.assign(range.all(), \"rock\")");
  need(std::any_of(
           s.stages.begin(), s.stages.end(),
           [](const auto& st) {
             return st.kind == coupling::Stage::Kind::Static || st.kind == coupling::Stage::Kind::Dynamic;
           }),
       "the deck never calls model.solve, so nothing would run: end it with e.g. "
       "model.solve{ static = true }");
}

void check_names(const Builder& b, std::vector<Problem>& out) {
  const auto& s = b.scene;
  const auto materials = keys_of(s.materials);
  for (const auto& a : s.material_assigns)
    if (!s.materials.count(a.material))
      out.push_back({a.line, fmt::format("material '{}' is not defined{}", a.material,
                                         suggestion(a.material, materials, "materials",
                                                    "material.define(\"name\", {...})"))});

  const auto joint_materials = keys_of(s.joint_materials);
  for (const auto& j : s.domain.joints)
    if (!j.material.empty() && !s.joint_materials.count(j.material))
      out.push_back({j.line, fmt::format("joint material '{}' is not defined{}", j.material,
                                         suggestion(j.material, joint_materials, "joint materials",
                                                    "joint.define(\"name\", {...})"))});

  std::vector<std::string> groups;
  for (const auto& g : s.groups) groups.push_back(g.name);
  for (const auto& r : b.group_refs)
    if (std::find(groups.begin(), groups.end(), r.name) == groups.end())
      out.push_back({r.line, fmt::format("group '{}' is not defined{}", r.name,
                                         suggestion(r.name, groups, "groups",
                                                    "zone.group(\"name\", range)"))});

  const auto boundaries = boundary_names(s.domain, s.stages);
  for (const auto& r : b.boundary_refs)
    if (std::find(boundaries.begin(), boundaries.end(), r.name) == boundaries.end())
      out.push_back({r.line, fmt::format("boundary '{}' is not defined{}", r.name,
                                         suggestion(r.name, boundaries,
                                                    "boundaries (edges of geom.domain, holes, "
                                                    "joints and excavations)",
                                                    "geom.domain{ ..., edges = {...} }"))});

  std::vector<std::string> walls;
  for (const auto& w : s.walls) walls.push_back(w.name);
  for (const auto& h : s.histories)
    if (!h.target.empty() && std::find(walls.begin(), walls.end(), h.target) == walls.end())
      out.push_back({h.line, fmt::format("wall '{}' is not defined{}", h.target,
                                         suggestion(h.target, walls, "walls",
                                                    "wall.add{ name = \"...\", ... }"))});
}

// Hole and joint names must be new: an edge name may repeat (an edge set), but a hole
// or joint that shares a name would silently take the other's boundary conditions.
void check_curve_names(const geometry::DomainSpec& d, const std::vector<coupling::Stage>& stages,
                       std::vector<Problem>& out) {
  std::map<std::string, std::string> used;  // name -> what used it
  for (const auto& e : d.edge_names)
    if (!e.empty()) used.emplace(e, fmt::format("an edge of geom.domain (line {})", d.line));
  auto claim = [&](const std::string& name, const char* kind, int line) {
    auto [it, fresh] = used.emplace(name, fmt::format("a {} (line {})", kind, line));
    if (!fresh)
      out.push_back({line, fmt::format("the {} name '{}' is already used by {}; give it "
                                       "another name",
                                       kind, name, it->second)});
  };
  for (const auto& h : d.holes) claim(h.name, "hole", h.line);
  for (const auto& j : d.joints) claim(j.name, "joint", j.line);
  for (const auto& st : stages)
    if (st.kind == coupling::Stage::Kind::Excavate) claim(st.excavation.outline.name, "excavation", st.line);
}

// A group defined through itself (zone.group("a", range.group("b")) and "b" through
// "a") could never be evaluated.
void check_group_cycles(const coupling::Scene& s, std::vector<Problem>& out) {
  std::map<std::string, std::set<std::string>> uses;
  for (const auto& g : s.groups) {
    std::set<std::string> boundaries;
    g.range.collect_names(uses[g.name], boundaries);
  }
  for (const auto& g : s.groups) {
    std::vector<std::string> path{g.name};
    std::set<std::string> seen;
    std::function<bool(const std::string&)> reaches_start = [&](const std::string& n) {
      for (const auto& next : uses[n]) {
        path.push_back(next);
        if (next == g.name) return true;
        if (seen.insert(next).second && reaches_start(next)) return true;
        path.pop_back();
      }
      return false;
    };
    if (reaches_start(g.name)) {
      std::string chain;
      for (const auto& p : path) chain += (chain.empty() ? "" : " -> ") + p;
      out.push_back({g.line, fmt::format("group '{}' is defined through itself ({}); define "
                                         "it from plain ranges",
                                         g.name, chain)});
    }
  }
}

}  // namespace

void check_complete(const Builder& b, int last_line) {
  std::vector<Problem> problems;
  check_required(b, last_line, problems);
  if (problems.empty()) {  // name errors are noise while whole parts are missing
    check_names(b, problems);
    check_curve_names(b.scene.domain, b.scene.stages, problems);
    check_group_cycles(b.scene, problems);
  }
  if (problems.empty()) return;
  std::stable_sort(problems.begin(), problems.end(),
                   [](const Problem& x, const Problem& y) { return x.line < y.line; });
  std::string message;
  for (const auto& p : problems)
    message += (message.empty() ? "" : "\n") + b.state->where(p.line) + p.text;
  throw DeckError(message);
}

}  // namespace nmmkit::io::detail
