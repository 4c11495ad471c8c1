// Good decks: what load_deck records in the Scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "deck_test_util.hpp"
#include "io/deck.hpp"

namespace nmmkit::test {
namespace {

using coupling::Range;
using coupling::Scene;
using coupling::Stage;
using io::DeckError;
using io::load_deck;

class Deck : public ::testing::Test {
 protected:
  // Loads kMinimalDeck followed by `extra` (whose first line is deck line 6).
  Scene load(const std::string& extra, const std::map<std::string, std::string>& params = {}) {
    return load_deck(dir.write("deck_" + std::to_string(count++) + ".lua", kMinimalDeck + extra),
                     params, log.logger());
  }
  // The DeckError message of a deck that must fail.
  std::string error_of(const std::string& text) {
    try {
      load_deck(dir.write("bad_" + std::to_string(count++) + ".lua", text), {}, log.logger());
    } catch (const DeckError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the deck loaded";
    return "";
  }
  TempDir dir;
  LogRecord log;
  int count = 0;
};

TEST_F(Deck, MinimalDeckFillsTheScene) {
  const std::string path = dir.write("tunnel.lua", kMinimalDeck);
  const Scene s = load_deck(path, {}, log.logger());
  EXPECT_EQ(s.deck_path, path);
  EXPECT_EQ(s.deck_name, "tunnel");
  EXPECT_EQ(s.deck_text, kMinimalDeck);
  EXPECT_EQ(s.model_line, 0);
  EXPECT_EQ(s.plane, coupling::Plane::Strain);
  EXPECT_DOUBLE_EQ(s.penalty_factor, 1e4);
  ASSERT_EQ(s.domain.outer.size(), 4u);
  EXPECT_EQ(s.domain.edge_names, (std::vector<std::string>{"bottom", "right", "top", "left"}));
  EXPECT_EQ(s.domain.line, 1);
  EXPECT_DOUBLE_EQ(s.cover.size, 1);
  EXPECT_EQ(s.cover.line, 2);
  ASSERT_EQ(s.materials.count("rock"), 1u);
  const auto& m = s.materials.at("rock");
  EXPECT_DOUBLE_EQ(m.E, 10e9);
  EXPECT_DOUBLE_EQ(m.nu, 0.25);
  EXPECT_DOUBLE_EQ(m.rho, 2500);
  EXPECT_EQ(m.line, 3);
  ASSERT_EQ(s.material_assigns.size(), 1u);
  EXPECT_EQ(s.material_assigns[0].material, "rock");
  EXPECT_EQ(s.material_assigns[0].line, 4);
  ASSERT_EQ(s.stages.size(), 1u);
  EXPECT_EQ(s.stages[0].kind, Stage::Kind::Static);
  EXPECT_EQ(s.stages[0].line, 5);
  EXPECT_FALSE(s.vtk.enabled);
}

TEST_F(Deck, DeckNameIsTheFolderOfDeckLua) {
  const Scene s = load_deck(dir.write("kirsch/deck.lua", kMinimalDeck), {}, log.logger());
  EXPECT_EQ(s.deck_name, "kirsch");
}

TEST_F(Deck, ModelSettings) {
  const Scene s = load(
      "model.new{ title = \"Kirsch\", plane = \"stress\", thickness = 0.5, gravity = {0, -9.81},\n"
      "           penalty = 1e6 }\n");
  EXPECT_EQ(s.title, "Kirsch");
  EXPECT_EQ(s.plane, coupling::Plane::Stress);
  EXPECT_DOUBLE_EQ(s.thickness, 0.5);
  EXPECT_DOUBLE_EQ(s.gravity.y(), -9.81);
  EXPECT_DOUBLE_EQ(s.penalty_factor, 1e6);
  EXPECT_EQ(s.model_line, 6);
}

TEST_F(Deck, Geometry) {
  const Scene s = load(
      "geom.hole{ circle = {center = {5, 5}, radius = 2}, segments = 8, name = \"tunnel\" }\n"
      "geom.hole{ polygon = {{1,1},{2,1},{2,2}} }\n"
      "geom.joint{ polyline = {{0,3},{4,3},{6,4}}, name = \"J1\", material = \"smooth\" }\n"
      "geom.joint{ polyline = {{7,7},{8,8}} }\n"
      "joint.define(\"smooth\", { kn = 5e10, ks = 2e10, friction = 30 })\n");
  const auto& d = s.domain;
  ASSERT_EQ(d.holes.size(), 2u);
  EXPECT_EQ(d.holes[0].name, "tunnel");
  EXPECT_EQ(d.holes[0].line, 6);
  ASSERT_EQ(d.holes[0].ring.size(), 8u);
  for (const auto& p : d.holes[0].ring) EXPECT_NEAR((p - Vec2(5, 5)).norm(), 2, 1e-12);
  EXPECT_EQ(d.holes[1].name, "hole1");  // default names count from 0, like edge<i>
  EXPECT_EQ(d.holes[1].ring.size(), 3u);
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[0].name, "J1");
  EXPECT_EQ(d.joints[0].material, "smooth");
  EXPECT_EQ(d.joints[0].polyline.size(), 3u);
  EXPECT_EQ(d.joints[0].line, 8);
  EXPECT_EQ(d.joints[1].name, "joint1");
  EXPECT_TRUE(d.joints[1].material.empty());
  const auto& j = s.joint_materials.at("smooth");
  EXPECT_DOUBLE_EQ(j.kn, 5e10);
  EXPECT_DOUBLE_EQ(j.ks, 2e10);
  EXPECT_DOUBLE_EQ(j.friction, 30);
}

TEST_F(Deck, CircleHoleDefaultsTo64Segments) {
  const Scene s = load("geom.hole{ circle = {center = {5, 5}, radius = 1} }\n");
  EXPECT_EQ(s.domain.holes.at(0).ring.size(), 64u);
}

TEST_F(Deck, UnnamedEdgesAreEdgeI) {
  const Scene s = load_deck(dir.write("edges.lua",
                                      "geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}} }\n"
                                      "cover.mesh{ size = 1 }\n"
                                      "material.define(\"rock\", { E = 1e9, nu = 0.2 })\n"
                                      "material.assign(range.all(), \"rock\")\n"
                                      "bc.fix(range.boundary(\"edge0\"), \"xy\")\n"
                                      "model.solve{ static = true }\n"),
                            {}, log.logger());
  EXPECT_EQ(s.domain.edge_names, std::vector<std::string>(4));
  EXPECT_TRUE(s.fixes.at(0).range.selects_segment("edge0", {5, 0}));
}

TEST_F(Deck, CoverRefinement) {
  const Scene s =
      load_deck(dir.write("refine.lua",
                          "geom.domain{ polygon = {{0,0},{10,0},{10,10},{0,10}} }\n"
                          "cover.mesh{ size = 2, refine = {\n"
                          "  { range = range.circle{center = {5, 5}, radius = 2}, size = 0.1 },\n"
                          "  { range = range.box{min = {0, 0}, max = {1, 1}}, size = 0.5 } } }\n"
                          "material.define(\"rock\", { E = 1e9, nu = 0.2 })\n"
                          "material.assign(range.all(), \"rock\")\n"
                          "model.solve{ static = true }\n"),
                {}, log.logger());
  EXPECT_DOUBLE_EQ(s.cover.size, 2);
  ASSERT_EQ(s.cover.refine.size(), 2u);
  EXPECT_DOUBLE_EQ(s.cover.refine[0].size, 0.1);
  EXPECT_DOUBLE_EQ(s.cover.refine[0].range.distance({5, 9}), 2);
  EXPECT_DOUBLE_EQ(s.cover.refine[1].size, 0.5);
  EXPECT_TRUE(s.cover.refine[1].range.contains({0.5, 0.5}));
  EXPECT_EQ(s.cover.line, 2);
}

TEST_F(Deck, Ranges) {
  const Scene s = load(
      "local r = range.circle{center = {0, 0}, radius = 4}\n"
      "zone.group(\"box\", range.box{min = {0, 0}, max = {2, 1}})\n"
      "zone.group(\"ring\", range.annulus{center = {0, 0}, radius = {1, 2}})\n"
      "zone.group(\"tri\", range.polygon{{0,0},{4,0},{0,4}})\n"
      "zone.group(\"up\", range.halfplane{point = {0, 1}, normal = {0, 1}})\n"
      "zone.group(\"fn\", range.fn(function(x, y) return x > y end))\n"
      "zone.group(\"ops\", (r + range.box{min = {9, 9}, max = {10, 10}}) - range.circle{center = "
      "{0, 0}, radius = 1})\n"
      "zone.group(\"both\", range.group(\"box\") * range.group(\"tri\"))\n"
      "bc.fix(range.boundary{\"top\", \"left\"} * range.box{min = {0, 5}, max = {10, 10}}, "
      "\"x\")\n");
  std::map<std::string, Range> g;
  for (const auto& grp : s.groups) g.emplace(grp.name, grp.range);
  ASSERT_EQ(g.size(), 7u);
  EXPECT_TRUE(g.at("box").contains({1, 0.5}));
  EXPECT_FALSE(g.at("box").contains({3, 0.5}));
  EXPECT_TRUE(g.at("ring").contains({1.5, 0}));
  EXPECT_FALSE(g.at("ring").contains({0.5, 0}));
  EXPECT_TRUE(g.at("tri").contains({1, 1}));
  EXPECT_FALSE(g.at("tri").contains({3, 3}));
  EXPECT_TRUE(g.at("up").contains({5, 2}));
  EXPECT_FALSE(g.at("up").contains({5, 0}));
  // range.fn calls back into Lua after load_deck returned: the state is kept alive.
  EXPECT_TRUE(g.at("fn").contains({2, 1}));
  EXPECT_FALSE(g.at("fn").contains({1, 2}));
  EXPECT_TRUE(g.at("ops").contains({3, 0}));
  EXPECT_FALSE(g.at("ops").contains({0.5, 0}));
  EXPECT_TRUE(g.at("ops").contains({9.5, 9.5}));
  EXPECT_FALSE(g.at("ops").contains({5, 5}));
  auto in = [](std::set<std::string> names) {
    return [names](const std::string& n) { return names.count(n) > 0; };
  };
  EXPECT_TRUE(g.at("both").contains({0, 0}, in({"box", "tri"})));
  EXPECT_FALSE(g.at("both").contains({0, 0}, in({"box"})));
  const auto& fix = s.fixes.at(0);
  EXPECT_TRUE(fix.x);
  EXPECT_FALSE(fix.y);
  EXPECT_TRUE(fix.range.selects_segment("left", {0, 7}));
  EXPECT_FALSE(fix.range.selects_segment("left", {0, 3}));
  EXPECT_TRUE(fix.range.selects_segment("top", {5, 10}));
  EXPECT_FALSE(fix.range.selects_segment("bottom", {5, 0}));
  EXPECT_EQ(fix.line, 14);
}

TEST_F(Deck, MaterialsAndZones) {
  const Scene s = load(
      "material.define(\"granite\", { E = 60e9, nu = 0.25, rho = 2650, tensile = 10e6,\n"
      "  cohesion = 30e6, friction = 35, jhb_C = 0.03, ref_rate = 2, weibull_m = 6, seed = 7 })\n"
      "material.assign(range.circle{center = {5, 5}, radius = 2}, \"granite\")\n"
      "zone.group(\"near\", range.annulus{ center = {5, 5}, radius = {1, 3} })\n"
      "zone.method(\"pnmm\", range.group(\"near\"), { particle_size = 0.05 })\n"
      "zone.method(\"nmm\", range.box{min = {0, 0}, max = {1, 1}})\n");
  const auto& m = s.materials.at("granite");
  EXPECT_DOUBLE_EQ(*m.tensile, 10e6);
  EXPECT_DOUBLE_EQ(*m.cohesion, 30e6);
  EXPECT_DOUBLE_EQ(*m.friction, 35);
  EXPECT_DOUBLE_EQ(m.jhb_C, 0.03);
  EXPECT_DOUBLE_EQ(m.ref_rate, 2);
  EXPECT_DOUBLE_EQ(*m.weibull_m, 6);
  EXPECT_EQ(m.seed, 7);
  EXPECT_FALSE(m.facet_criterion);  // "principal" unless criterion = "facet"
  EXPECT_EQ(m.line, 6);
  EXPECT_FALSE(s.materials.at("rock").tensile.has_value());
  ASSERT_EQ(s.material_assigns.size(), 2u);
  EXPECT_TRUE(s.material_assigns[1].range.contains({5, 6}));
  ASSERT_EQ(s.zone_methods.size(), 2u);
  EXPECT_EQ(s.zone_methods[0].method, "pnmm");
  EXPECT_DOUBLE_EQ(s.zone_methods[0].particle_size, 0.05);
  EXPECT_EQ(s.zone_methods[0].line, 10);
  EXPECT_EQ(s.zone_methods[1].method, "nmm");
}

TEST_F(Deck, ContactAndWalls) {
  const Scene s = load(
      "contact.params{ kn = 100e9, friction = 30, max_open_close = 12 }\n"
      "wall.add{ name = \"platen\", point = {0, 10}, normal = {0, -2}, velocity = {0, -0.1} }\n"
      "history.add(\"P\", \"wall_force_y\", \"platen\")\n");
  EXPECT_DOUBLE_EQ(*s.contact.kn, 100e9);
  EXPECT_FALSE(s.contact.ks.has_value());
  EXPECT_DOUBLE_EQ(s.contact.friction, 30);
  EXPECT_EQ(s.contact.max_open_close, 12);
  EXPECT_EQ(s.contact.line, 6);
  ASSERT_EQ(s.walls.size(), 1u);
  EXPECT_EQ(s.walls[0].name, "platen");
  EXPECT_DOUBLE_EQ(s.walls[0].normal.y(), -1);  // made unit
  EXPECT_DOUBLE_EQ(s.walls[0].velocity.y(), -0.1);
  EXPECT_EQ(s.histories.at(0).target, "platen");
}

TEST_F(Deck, BoundaryConditionsAndLoads) {
  const Scene s = load(
      "bc.fix(range.boundary(\"bottom\"), \"xy\")\n"
      "bc.displacement(range.boundary(\"left\"), { x = 0.5, y = function(t, x, y) return t + 10 * "
      "y end })\n"
      "bc.traction(range.boundary(\"top\"), { {{0, 0}, {1, 2e6}, {2, 0}}, -1e6 })\n"
      "bc.traction(range.boundary(\"top\"), function(t) return t, -2 * t end)\n"
      "bc.stress(range.boundary(\"right\"), { sxx = -5e6, syy = function(t) return 3 * t end })\n"
      "bc.pressure(range.boundary(\"right\"), function(t, x, y) return x * y + t end)\n"
      "bc.pressure(range.boundary(\"right\"), {{0, 1}, {1, 3}})\n"
      "bc.viscous(range.boundary{\"left\", \"right\"})\n"
      "load.body(range.all(), {0, -9.81 * 2500})\n"
      "stress.initial(range.all(), { sxx = -5e6, syy = -10e6 })\n");
  const auto& fix = s.fixes.at(0);
  EXPECT_TRUE(fix.x && fix.y);
  const auto& d = s.displacements.at(0);
  ASSERT_TRUE(d.x && d.y);
  EXPECT_TRUE(d.x->is_constant());
  EXPECT_DOUBLE_EQ((*d.x)(3), 0.5);
  EXPECT_TRUE(d.y->depends_on_position());
  EXPECT_DOUBLE_EQ((*d.y)(2, 0, 0.5), 7);
  ASSERT_EQ(s.tractions.size(), 2u);
  EXPECT_DOUBLE_EQ(s.tractions[0].tx(0.5), 1e6);  // piecewise linear
  EXPECT_DOUBLE_EQ(s.tractions[0].tx(1.5), 1e6);
  EXPECT_DOUBLE_EQ(s.tractions[0].tx(3), 0);  // zero outside
  EXPECT_DOUBLE_EQ(s.tractions[0].ty(9), -1e6);
  EXPECT_DOUBLE_EQ(s.tractions[1].tx(4), 4);  // one function, two results
  EXPECT_DOUBLE_EQ(s.tractions[1].ty(4), -8);
  EXPECT_FALSE(s.tractions[1].tx.depends_on_position());
  const auto& bs = s.boundary_stresses.at(0);
  EXPECT_DOUBLE_EQ(bs.sxx(0), -5e6);
  EXPECT_DOUBLE_EQ(bs.syy(2), 6);
  EXPECT_DOUBLE_EQ(bs.sxy(2), 0);
  ASSERT_EQ(s.pressures.size(), 2u);
  EXPECT_TRUE(s.pressures[0].p.depends_on_position());
  EXPECT_DOUBLE_EQ(s.pressures[0].p(1, 2, 3), 7);
  EXPECT_DOUBLE_EQ(s.pressures[1].p(0.5), 2);
  EXPECT_EQ(s.viscous.size(), 1u);
  EXPECT_DOUBLE_EQ(s.body_forces.at(0).by(0), -9.81 * 2500);
  const auto& si = s.initial_stresses.at(0);
  EXPECT_DOUBLE_EQ(si.sxx(0), -5e6);
  EXPECT_DOUBLE_EQ(si.syy(0), -10e6);
  EXPECT_DOUBLE_EQ(si.sxy(0), 0);
  EXPECT_FALSE(si.lithostatic);
  EXPECT_EQ(si.line, 15);
}

TEST_F(Deck, HistoryOutputAndStages) {
  const Scene s = load(
      "history.add(\"crown_uy\", \"displacement_y\", {5, 9})\n"
      "history.add(\"ek\", \"kinetic_energy\")\n"
      "output.vtk{ every = 10 }\n"
      "model.reset_displacement()\n"
      "model.solve{ time = 0.012, dt = 2e-5 }\n"
      "model.solve{ time = 0.01, dt = 1e-6, scheme = \"explicit\" }\n"
      "model.solve{ time = 1, dt = 0.1, beta = 0.3, gamma = 0.6, mass = \"lumped\" }\n");
  ASSERT_EQ(s.histories.size(), 2u);
  EXPECT_EQ(s.histories[0].quantity, "displacement_y");
  ASSERT_TRUE(s.histories[0].point.has_value());
  EXPECT_DOUBLE_EQ(s.histories[0].point->y(), 9);
  EXPECT_FALSE(s.histories[1].point.has_value());
  EXPECT_TRUE(s.vtk.enabled);
  EXPECT_EQ(s.vtk.every, 10);
  ASSERT_EQ(s.stages.size(), 5u);
  EXPECT_EQ(s.stages[1].kind, Stage::Kind::ResetDisplacement);
  EXPECT_EQ(s.stages[2].kind, Stage::Kind::Dynamic);
  EXPECT_EQ(s.stages[2].scheme, "newmark");
  EXPECT_EQ(s.stages[2].mass, "consistent");
  EXPECT_DOUBLE_EQ(s.stages[2].time, 0.012);
  EXPECT_DOUBLE_EQ(s.stages[2].dt, 2e-5);
  EXPECT_EQ(s.stages[3].scheme, "explicit");
  EXPECT_EQ(s.stages[3].mass, "lumped");
  EXPECT_DOUBLE_EQ(s.stages[4].beta, 0.3);
  EXPECT_DOUBLE_EQ(s.stages[4].gamma, 0.6);
  EXPECT_EQ(s.stages[4].line, 12);
}

TEST_F(Deck, ParamsBecomeNumbersOrStrings) {
  const Scene s = load(
      "assert(type(param.h) == 'number' and param.h == 0.5)\n"
      "assert(param.pulse == 2e7)\n"
      "assert(param.label == 'run-1')\n"
      "assert(param.missing == nil)\n"
      "model.new{ title = param.label, thickness = param.h }\n",
      {{"h", "0.5"}, {"pulse", "20e6"}, {"label", "run-1"}});
  EXPECT_EQ(s.title, "run-1");
  EXPECT_DOUBLE_EQ(s.thickness, 0.5);
}

TEST_F(Deck, PrintGoesToTheLogAndLateLoadsWarn) {
  // bc.* after a model.solve are staged (they act from the next stage on): no warning;
  // the unstaged scene (load.body here) warns once.
  const Scene s = load(
      "print('hello', 42)\nlocal top = bc.fix(range.boundary('top'), 'x')\n"
      "load.body(range.all(), {0, -1})\nload.body(range.all(), {0, -2})\n");
  ASSERT_GE(log.lines.size(), 2u);
  EXPECT_EQ(log.lines[0].first, LogLevel::Info);
  EXPECT_EQ(log.lines[0].second, "hello\t42");
  EXPECT_EQ(log.lines[1].first, LogLevel::Warn);
  EXPECT_NE(log.lines[1].second.find(":8: load.body comes after model.solve (line 5)"), std::string::npos)
      << log.lines[1].second;
  EXPECT_EQ(log.lines.size(), 2u);  // warned once
  ASSERT_FALSE(s.fixes.empty());
  EXPECT_EQ(s.fixes.back().window.from, 1);
  EXPECT_FALSE(s.fixes.back().window.contains(0));
  EXPECT_TRUE(s.fixes.back().window.contains(1));
}

TEST_F(Deck, ConditionHandlesEndTheirStages) {
  // Deck lines: the minimal deck's model.solve at 5 (stage 0), these from line 6.
  const Scene s = load(
      "local side = bc.fix(range.boundary('left'), 'x')\n"
      "local push = bc.traction(range.boundary('top'), {0, -1e6})\n"
      "model.solve{ static = true }\n"
      "side:remove()\n"
      "push:remove()\n"
      "model.solve{ time = 0.01, dt = 1e-4 }\n");
  ASSERT_EQ(s.fixes.size(), 1u);
  const auto& w = s.fixes.front().window;
  EXPECT_EQ(w.from, 1);
  EXPECT_EQ(w.until, 2);
  EXPECT_TRUE(w.keep_reaction);
  EXPECT_EQ(w.removed_line, 9);
  EXPECT_TRUE(w.contains(1));
  EXPECT_FALSE(w.contains(0) || w.contains(2));
  EXPECT_EQ(s.tractions.front().window.until, 2);
  // Release needs a condition of the first stage (its share of the reactions locked by
  // resets is known only then).
  try {
    (void)load("local side = bc.fix(range.boundary('left'), 'x')\nmodel.solve{ static = true }\n"
               "side:remove{ reaction = 'release' }\nmodel.solve{ static = true }\n");
    ADD_FAILURE() << "a late condition was released";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(":8: remove: bc.fix (line 6) starts after the first stage"), std::string::npos)
        << e.what();
  }
}

TEST_F(Deck, SandboxHasNoFilesOrProcess) {
  load(
      "assert(type(load) == 'table')\n"  // the deck table load.body shadows Lua's load()
      "assert(io == nil and os == nil and require == nil and dofile == nil and loadfile == nil)\n"
      "assert(debug == nil and package == nil)\n"
      "assert(math.sqrt(4) == 2 and string.format('%d', 3) == '3' and table.concat({1,2}) == "
      "'12')\n");
}

TEST_F(Deck, ErrorsInsideKeptFunctionsNameTheDeckLine) {
  const std::string path =
      dir.write("late.lua", std::string(kMinimalDeck) +
                                "bc.pressure(range.boundary('top'), function(t)\n"
                                "  if t > 1 then error('pulse too late') end\n"
                                "  return t\n"
                                "end)\n"
                                "bc.pressure(range.boundary('top'), function(t) return nil end)\n"
                                "zone.group('g', range.fn(function(x, y) return 1 end))\n");
  const Scene s = load_deck(path, {}, log.logger());
  EXPECT_DOUBLE_EQ(s.pressures.at(0).p(0.5), 0.5);
  try {
    s.pressures[0].p(2);
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":7: pulse too late"), std::string::npos)
        << e.what();
  }
  try {
    s.pressures.at(1).p(0);
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_NE(
        std::string(e.what()).find(path + ":10: the function defined here must return a number"),
        std::string::npos)
        << e.what();
  }
  try {
    (void)s.groups.at(0).range.contains({0, 0});
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  path + ":11: the function defined here must return true or false"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(Deck, KeptFunctionsCannotCallDeckFunctions) {
  const std::string path =
      dir.write("sneaky.lua", std::string(kMinimalDeck) +
                                  "bc.pressure(range.boundary('top'), function(t) model.solve{ "
                                  "static = true } return 0 end)\n");
  const Scene s = load_deck(path, {}, log.logger());
  try {
    s.pressures.at(0).p(0);
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_NE(
        std::string(e.what()).find(path + ":6: model.solve: deck functions can be called only"),
        std::string::npos)
        << e.what();
  }
}

TEST_F(Deck, LongPathsAreNotCut) {
  // Lua shortens chunk names over 60 characters; messages must still carry the full path.
  const std::string path = dir.write(std::string(80, 'd') + "/deck.lua", "local x = \n");
  try {
    load_deck(path, {}, log.logger());
    ADD_FAILURE();
  } catch (const DeckError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

TEST_F(Deck, ErrorsInHelperFunctionsNameTheCallingLine) {
  const std::string m = error_of(std::string(kMinimalDeck) +
                                 "local function rock(E)\n"
                                 "  material.define('soft', { E = E, nu = 0.3 })\n"
                                 "end\n"
                                 "rock(-1)\n");
  EXPECT_NE(m.find(":7: material.define: E must be > 0"), std::string::npos) << m;
}

TEST_F(Deck, SeveralEndProblemsAreAllReported) {
  const std::string m = error_of(std::string(kMinimalDeck) +
                                 "material.assign(range.all(), 'rok')\n"
                                 "bc.fix(range.boundary('lft'), 'x')\n");
  EXPECT_NE(m.find(":6: material 'rok' is not defined; did you mean 'rock'?"), std::string::npos)
      << m;
  EXPECT_NE(m.find("\n"), std::string::npos);
  EXPECT_NE(m.find(":7: boundary 'lft' is not defined; did you mean 'left'?"), std::string::npos)
      << m;
}

TEST_F(Deck, MissingFileIsADeckError) {
  EXPECT_THROW(load_deck((dir.path() / "none.lua").string(), {}, log.logger()), DeckError);
}

TEST(DeckFunctionNames, AreUniqueAndQualified) {
  const auto names = io::deck_function_names();
  const std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
  for (const char* n : {"model.new",       "geom.domain",     "geom.hole",
                        "geom.joint",      "cover.mesh",      "range.all",
                        "range.box",       "range.circle",    "range.annulus",
                        "range.polygon",   "range.halfplane", "range.fn",
                        "range.group",     "range.boundary",  "material.define",
                        "material.assign", "joint.define",    "zone.group",
                        "zone.method",     "zone.adaptive",   "contact.params",  "wall.add",
                        "bc.fix",          "bc.displacement", "bc.traction",
                        "bc.stress",       "bc.pressure",     "bc.viscous",
                        "load.body",       "stress.initial",  "history.add",
                        "output.vtk",      "output.fragments", "output.checkpoint", "model.solve",  "model.reset_displacement", "model.excavate"})
    EXPECT_EQ(unique.count(n), 1u) << n;
  EXPECT_EQ(names.size(), 37u);
}

}  // namespace
}  // namespace nmmkit::test
