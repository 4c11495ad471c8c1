#include "io/deck_state.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <lua.hpp>
#include <utility>

#include "io/deck.hpp"

namespace nmmkit::io::detail {

namespace {
const char kStateKey = 0;  // its address keys the LuaState* in the registry
constexpr int kHookEvery = 1000;  // instructions between two calls of the count hook

// As luaL_newstate's: an error outside any protected call is a bug; say what it was.
int panic(lua_State* L) {
  const char* message = lua_tostring(L, -1);
  std::fprintf(stderr, "nmmkit: unprotected Lua error: %s\n", message ? message : "(not a string)");
  return 0;  // Lua aborts
}
}  // namespace

// Lua's allocator contract (lua_Alloc): free at new_size 0; `old_size` is the block's size
// only when `block` is not null. Refuses growth past limits_.max_memory.
void* LuaState::allocate(void* self, void* block, std::size_t old_size, std::size_t new_size) {
  auto* s = static_cast<LuaState*>(self);
  const auto held = static_cast<long long>(block ? old_size : 0);
  if (new_size == 0) {
    std::free(block);
    s->bytes_ -= held;
    return nullptr;
  }
  const auto grow = static_cast<long long>(new_size) - held;
  if (grow > 0 && s->bytes_ + grow > static_cast<long long>(s->limits_.max_memory)) return nullptr;
  void* p = std::realloc(block, new_size);
  if (p) s->bytes_ += grow;
  return p;
}

void LuaState::count_hook(lua_State* L, lua_Debug*) {
  LuaState& s = of(L);
  s.instructions_ += kHookEvery;
  if (s.instructions_ <= s.limits_.max_instructions) return;
  lua_pushfstring(L, "%sthe deck ran more than %I Lua instructions (the limit of this run)",
                  s.where(s.current_line(0)).c_str(), static_cast<lua_Integer>(s.limits_.max_instructions));
  lua_error(L);
}

LuaState::LuaState(std::string path, Logger log, const DeckLimits& limits)
    : limits_(limits),
      L_(limits.max_memory > 0 ? lua_newstate(allocate, this) : luaL_newstate(), lua_close),
      path_(std::move(path)),
      log_(std::move(log)) {
  if (!L_) throw DeckError(path_ + ": cannot create a Lua state (out of memory)");
  if (limits.max_memory > 0) lua_atpanic(L(), panic);
  lua_pushlightuserdata(L(), this);
  lua_rawsetp(L(), LUA_REGISTRYINDEX, &kStateKey);
  if (limits.max_instructions > 0) lua_sethook(L(), count_hook, LUA_MASKCOUNT, kHookEvery);
  // Learn how Lua abbreviates this chunk name: compile an empty chunk under it.
  const std::string chunk = "@" + path_;
  if (luaL_loadbuffer(L(), "", 0, chunk.c_str()) == LUA_OK) {
    lua_Debug ar;
    lua_getinfo(L(), ">S", &ar);  // pops the function
    short_src_ = ar.short_src;
  } else {
    lua_pop(L(), 1);
    short_src_ = path_;
  }
}

LuaState::~LuaState() { L_.reset(); }

LuaState& LuaState::of(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kStateKey);
  auto* s = static_cast<LuaState*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return *s;
}

std::string LuaState::full_message(std::string message) const {
  const std::string cut = short_src_ + ":";
  if (short_src_ != path_ && message.compare(0, cut.size(), cut) == 0)
    message.replace(0, short_src_.size(), path_);
  return message;
}

int LuaState::current_line(int level) const {
  const std::string chunk = "@" + path_;
  int any_lua_line = 0;
  lua_Debug ar;
  for (; lua_getstack(L(), level, &ar); ++level) {
    lua_getinfo(L(), "Sl", &ar);
    if (ar.currentline <= 0) continue;  // a C function
    if (chunk == ar.source) return ar.currentline;
    if (!any_lua_line) any_lua_line = ar.currentline;
  }
  return any_lua_line;
}

int message_handler(lua_State* L) {
  if (lua_type(L, 1) == LUA_TSTRING) return 1;
  if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
  const LuaState& state = LuaState::of(L);
  lua_pushfstring(L, "%s:%d: error(...) was given a %s value instead of a message",
                  state.path().c_str(), state.current_line(1), luaL_typename(L, 1));
  return 1;
}

LuaFunction::LuaFunction(std::shared_ptr<LuaState> state, int index) : state_(std::move(state)) {
  lua_State* L = state_->L();
  lua_Debug ar;
  lua_pushvalue(L, index);
  lua_getinfo(L, ">Su", &ar);  // pops the copy
  line_defined_ = ar.linedefined;
  nparams_ = ar.nparams;
  lua_pushvalue(L, index);
  ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
}

LuaFunction::~LuaFunction() {
  std::lock_guard<std::mutex> lock(state_->mutex());
  luaL_unref(state_->L(), LUA_REGISTRYINDEX, ref_);
}

void LuaFunction::call(std::initializer_list<double> args, int nresults, int& base) const {
  lua_State* L = state_->L();
  base = lua_gettop(L);
  lua_pushcfunction(L, message_handler);
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref_);
  for (double a : args) lua_pushnumber(L, a);
  if (lua_pcall(L, static_cast<int>(args.size()), nresults, base + 1) != LUA_OK) {
    std::string message = lua_tostring(L, -1);
    lua_settop(L, base);
    throw DeckError(state_->full_message(std::move(message)));
  }
}

void LuaFunction::bad_result(int base, const char* expected, int which) const {
  lua_State* L = state_->L();
  const std::string got = luaL_typename(L, base + 1 + which);
  lua_settop(L, base);
  throw DeckError(state_->where(line_defined_) + "the function defined here must return " +
                  expected + (which > 1 ? " as result " + std::to_string(which) : "") +
                  ", but returned " + (got == "number" ? "a non-finite number" : got));
}

double LuaFunction::number(std::initializer_list<double> args, int which) const {
  std::lock_guard<std::mutex> lock(state_->mutex());
  lua_State* L = state_->L();
  int base = 0;
  call(args, which, base);
  const int at = base + 1 + which;  // base + handler + results 1..which
  if (lua_type(L, at) != LUA_TNUMBER || !std::isfinite(lua_tonumber(L, at)))
    bad_result(base, "a number", which);
  const double v = lua_tonumber(L, at);
  lua_settop(L, base);
  return v;
}

bool LuaFunction::boolean(std::initializer_list<double> args) const {
  std::lock_guard<std::mutex> lock(state_->mutex());
  lua_State* L = state_->L();
  int base = 0;
  call(args, 1, base);
  if (lua_type(L, base + 2) != LUA_TBOOLEAN) bad_result(base, "true or false", 1);
  const bool v = lua_toboolean(L, base + 2);
  lua_settop(L, base);
  return v;
}

}  // namespace nmmkit::io::detail
