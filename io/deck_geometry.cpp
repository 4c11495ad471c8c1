// geom.domain, geom.hole, geom.joint, cover.mesh: the physical domain and the
// mathematical cover. Geometric validity (self-intersections, holes outside the domain)
// is checked by geometry::validate_domain when the model is built; here only the shape
// of the input.
#include <fmt/format.h>

#include <cmath>
#include <lua.hpp>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"
#include "io/deck_range.hpp"

namespace nmmkit::io::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

Polygon polygon_of(const TableArg& t, const char* key, const std::string& hint) {
  Polygon ring = t.points(key, hint);
  if (ring.size() < 3)
    fail(fmt::format("{} needs at least 3 points {{x, y}}, got {}", t.name(key), ring.size()));
  return ring;
}

int domain(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "geom.domain{ polygon = {{0,0},{1,0},{1,1}}, edges = {...} }");
  auto& d = b.scene.domain;
  if (d.line)
    fail(
        fmt::format("already called at line {}; a deck has one domain "
                    "(cut it with geom.hole and geom.joint)",
                    d.line));
  TableArg t(L, 1, "argument 1", {"polygon", "edges"});
  d.outer =
      polygon_of(t, "polygon", "the outer boundary, e.g. polygon = {{0,0},{10,0},{10,10},{0,10}}");
  d.edge_names = t.opt_strings("edges").value_or(std::vector<std::string>(d.outer.size()));
  if (d.edge_names.size() != d.outer.size())
    fail(
        fmt::format("edges names {} edges but the polygon has {} (edge i runs from vertex i "
                    "to vertex i+1): give one name per vertex",
                    d.edge_names.size(), d.outer.size()));
  d.line = b.line;
  return 0;
}

int hole(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "geom.hole{ circle = {center = {0,0}, radius = 1}, name = \"tunnel\" }");
  TableArg t(L, 1, "argument 1", {"circle", "segments", "polygon", "name"});
  geometry::Hole h = read_outline(L, t, "hole", fmt::format("hole{}", b.scene.domain.holes.size()));
  h.line = b.line;
  b.scene.domain.holes.push_back(std::move(h));
  return 0;
}

int joint(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "geom.joint{ polyline = {{x,y}, {x,y}}, name = \"J1\" }");
  TableArg t(L, 1, "argument 1", {"polyline", "name", "material"});
  geometry::Joint j;
  j.polyline = t.points("polyline", "its points, e.g. polyline = {{0,0},{5,5}}");
  if (j.polyline.size() < 2)
    fail(fmt::format("polyline needs at least 2 points {{x, y}}, got {}", j.polyline.size()));
  j.name = t.string_or("name", fmt::format("joint{}", b.scene.domain.joints.size()));
  j.material = t.string_or("material", "");  // checked against joint.define at the end
  j.line = b.line;
  b.scene.domain.joints.push_back(std::move(j));
  return 0;
}

int cover_mesh(lua_State* L, Builder& b) {
  check_arg_count(L, 1, 1, "cover.mesh{ size = 1.0 }");
  if (b.scene.cover.line)
    fail(
        fmt::format("already called at line {}; a deck has one cover (refine "
                    "it with refine = {{...}})",
                    b.scene.cover.line));
  TableArg t(L, 1, "argument 1", {"size", "refine"});
  auto& c = b.scene.cover;
  c.size = t.number("size", "the target triangle edge length in m, e.g. size = 1.0");
  check_positive(c.size, "size", " (m)");
  c.refine = read_refine(L, b, t);
  c.line = b.line;
  return 0;
}

}  // namespace

std::vector<coupling::Refine> read_refine(lua_State* L, Builder& b, const TableArg& t) {
  std::vector<coupling::Refine> out;
  if (!t.has("refine")) return out;
  const int list = t.push("refine");
  const int n = list_length(L, list, "refine");
  for (int i = 1; i <= n; ++i) {
    lua_rawgeti(L, list, i);
    const std::string prefix = fmt::format("refine[{}].", i);
    TableArg r(L, -1, "refine[" + std::to_string(i) + "]", {"range", "size"}, prefix);
    lua_pushstring(L, "range");
    lua_rawget(L, -2);
    if (lua_isnil(L, -1)) r.missing("range", "where to refine, e.g. range = range.circle{...}");
    const coupling::Range& range = to_area(L, -1, b, prefix + "range");
    try {
      (void)range.distance(Vec2(0, 0));
    } catch (const std::invalid_argument&) {
      fail(prefix +
           "range cannot use range.fn or range.group: grading the size needs a "
           "distance; use box, circle, annulus, polygon or halfplane");
    }
    const double size = r.number("size", "the size in m inside the range, e.g. size = 0.1");
    check_positive(size, prefix + "size", " (m)");
    out.push_back({range, size, b.line});
    lua_pop(L, 2);
  }
  lua_pop(L, 1);
  return out;
}

geometry::Hole read_outline(lua_State* L, const TableArg& t, const char* what, const std::string& default_name) {
  const bool circle = t.has("circle");
  if (circle == t.has("polygon"))
    fail(fmt::format("give the {} as exactly one of circle = {{center = {{x, y}}, radius = r}} or "
                     "polygon = {{{{x, y}}, ...}}",
                     what));
  geometry::Hole h;
  if (circle) {
    const int at = t.push("circle");
    TableArg c(L, at, "circle", {"center", "radius"}, "circle.");
    const Vec2 center = c.vec2("center", "e.g. circle = {center = {0, 0}, radius = 1}");
    const double r = c.number("radius", "in m, e.g. circle = {center = {0, 0}, radius = 1}");
    lua_pop(L, 1);
    check_positive(r, "circle.radius", " (m)");
    const int n = t.integer_or("segments", 64);
    if (n < 3) fail(fmt::format("segments must be >= 3 (the circle is a polygon), got {}", n));
    for (int i = 0; i < n; ++i) {
      // Vertices on the axes are exact (cos 90° is 6e-17 in floating point), so a hole
      // centred on a symmetry edge meets it exactly instead of leaving a sliver.
      const int quarter = 4 * i % n == 0 ? 4 * i / n : -1;
      const double a = 2 * kPi * i / n;
      const double cx = quarter == 0 ? 1 : quarter == 2 ? -1 : (quarter == 1 || quarter == 3) ? 0 : std::cos(a);
      const double sy = quarter == 1 ? 1 : quarter == 3 ? -1 : (quarter == 0 || quarter == 2) ? 0 : std::sin(a);
      h.ring.emplace_back(center.x() + r * cx, center.y() + r * sy);
    }
  } else {
    if (t.has("segments")) fail(fmt::format("segments applies to a circle {} only: remove it", what));
    h.ring = polygon_of(t, "polygon", "e.g. polygon = {{0,0},{1,0},{1,1}}");
  }
  h.name = t.string_or("name", default_name);
  return h;
}

const std::vector<DeckFunction>& geometry_functions() {
  static const std::vector<DeckFunction> fs = {{"geom", "domain", domain},
                                               {"geom", "hole", hole},
                                               {"geom", "joint", joint},
                                               {"cover", "mesh", cover_mesh}};
  return fs;
}

}  // namespace nmmkit::io::detail
