#pragma once
// Load values from the deck: a number, a function of time (or of time and position),
// or a table of {t, value} points.
#include <string>
#include <utility>

#include "coupling/value.hpp"
#include "io/deck_builder.hpp"

struct lua_State;

namespace nmmkit::io::detail {

enum class Position { Allowed, NotAllowed };

/// A scalar value at `index`. function(t, x, y) (3 or more parameters) depends on
/// position, which must be Allowed; function(t) depends on time only.
coupling::Value to_value(lua_State* L, int index, Builder& b, const std::string& what,
                         Position position);
/// A vector value: {vx, vy} of scalar values, or one function returning two values.
std::pair<coupling::Value, coupling::Value> to_vector_value(lua_State* L, int index, Builder& b,
                                                            const std::string& what,
                                                            Position position);

}  // namespace nmmkit::io::detail
