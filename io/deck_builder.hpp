#pragma once
// What the deck functions share while a deck runs: the scene being recorded and the
// names referenced before they may be defined (checked when the deck finishes).
#include <memory>
#include <string>
#include <vector>

#include "coupling/log.hpp"
#include "coupling/scene.hpp"
#include "io/deck_state.hpp"

struct lua_State;

namespace nmmkit::io::detail {

/// A name used at `line` that must be defined by the end of the deck.
struct NameRef {
  std::string name;
  int line = 0;
};

struct Builder {
  std::shared_ptr<LuaState> state;
  coupling::Scene scene;
  /// The ranges made so far; a range userdata in Lua holds only its index here, so the
  /// Lua state never owns C++ objects that point back at it (no ownership cycle).
  std::vector<coupling::Range> ranges;
  std::vector<NameRef> boundary_refs, group_refs;
  int line = 0;  // the deck line of the call being run
  bool warned_after_solve = false;

  /// The builder of the deck now running in `L`; fails once the deck has finished
  /// (a load function that calls deck functions).
  static Builder& of(lua_State* L);
  void warn(const std::string& message) const;
};

/// A deck function: reads its arguments from the Lua stack and records into the scene;
/// returns the number of results it pushed. Throws ArgError (or any std::exception) on
/// bad input; the dispatcher adds the deck line.
using DeckImpl = int (*)(lua_State* L, Builder& b);
struct DeckFunction {
  const char* table;
  const char* name;
  DeckImpl impl;
};

// The deck functions by concern, in the order of DECK.md.
const std::vector<DeckFunction>& model_functions();     // model.new
const std::vector<DeckFunction>& geometry_functions();  // geom.*, cover.mesh
const std::vector<DeckFunction>& range_functions();     // range.*
const std::vector<DeckFunction>& material_functions();  // material.*, joint, zone
const std::vector<DeckFunction>& contact_functions();   // contact.params, wall.add
const std::vector<DeckFunction>& load_functions();      // bc.*, load.body, stress.initial
const std::vector<DeckFunction>& output_functions();    // history.add, output.vtk
const std::vector<DeckFunction>& stage_functions();     // model.solve, reset_displacement

class TableArg;  // io/deck_args.hpp
/// An outline as geom.hole and model.excavate take it from table `t`: circle = {center,
/// radius} (a polygon of `segments` vertices, default 64) or polygon = {{x, y}, ...}, and
/// its name (default `default_name`). `what` names it in errors ("hole").
geometry::Hole read_outline(lua_State* L, const TableArg& t, const char* what, const std::string& default_name);

/// The `refine = { {range = ..., size = ...}, ... }` list of table `t` (cover.mesh,
/// zone.method): area ranges with a distance, sizes > 0 (m). Empty when absent.
std::vector<coupling::Refine> read_refine(lua_State* L, Builder& b, const TableArg& t);

/// Pushes `f` as a Lua C function that runs it with the deck's error handling.
void push_deck_function(lua_State* L, const DeckFunction& f);

/// Items defined after the first model.solve still apply to every stage; say so once.
void warn_if_after_solve(Builder& b, const std::string& function);

/// The end-of-deck checks: required items, and every name referenced before it could
/// be defined. Throws DeckError listing every problem, each with its line.
void check_complete(const Builder& b, int last_line);

}  // namespace nmmkit::io::detail
