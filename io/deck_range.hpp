#pragma once
// Ranges as Lua userdata (range.* and the + * - operators).
#include <string>

#include "coupling/range.hpp"
#include "io/deck_builder.hpp"

struct lua_State;

namespace nmmkit::io::detail {

bool is_range(lua_State* L, int index);
/// The range at `index`; fails naming `what` when it is not one.
const coupling::Range& to_range(lua_State* L, int index, const Builder& b, const std::string& what);
/// Fails unless `r` has `kind`, with a hint at the range of the right kind.
void check_kind(const coupling::Range& r, coupling::Range::Kind kind, const std::string& what);
/// to_range + check_kind.
const coupling::Range& to_area(lua_State* L, int index, const Builder& b, const std::string& what);
const coupling::Range& to_boundary(lua_State* L, int index, const Builder& b,
                                   const std::string& what);

/// Installs the range metatable (its + * - operators) into the state.
void register_range_type(lua_State* L);

}  // namespace nmmkit::io::detail
