// load_deck: the sandboxed Lua state, the dispatcher every deck function runs through,
// and the run itself. The deck functions live in io/deck_<concern>.cpp.
#include "io/deck.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <lua.hpp>
#include <sstream>

#include "io/deck_args.hpp"
#include "io/deck_builder.hpp"
#include "io/deck_range.hpp"

namespace nmmkit::io {

namespace detail {

namespace {

const char kBuilderKey = 0;  // its address keys the running Builder* in the registry

const std::vector<const std::vector<DeckFunction>*>& all_functions() {
  static const std::vector<const std::vector<DeckFunction>*> lists = {
      &model_functions(),   &geometry_functions(), &range_functions(),  &material_functions(),
      &contact_functions(), &load_functions(),     &output_functions(), &stage_functions()};
  return lists;
}

// Tables whose functions describe the scene, which is the same for every stage (bc.* are
// staged: each acts from the next model.solve on, until its handle:remove()).
bool unstaged(const std::string& table) {
  return table != "model" && table != "range" && table != "history" && table != "output" && table != "bc";
}

std::string label_of(const DeckFunction& f) {
  return f.table ? std::string(f.table) + "." + f.name : f.name;
}

// Every deck function runs through here: C++ exceptions stop at this frame and become
// Lua errors carrying "file:line: table.function: ". No C++ object with a destructor
// may be alive when lua_error jumps (Lua is C and unwinds by longjmp).
int dispatch(lua_State* L) {
  const auto* f = static_cast<const DeckFunction*>(lua_touserdata(L, lua_upvalueindex(1)));
  try {
    Builder& b = Builder::of(L);
    b.line = b.state->current_line(1);
    if (f->table && unstaged(f->table)) warn_if_after_solve(b, label_of(*f));
    return f->impl(L, b);
  } catch (const std::exception& e) {
    const LuaState& state = LuaState::of(L);
    const std::string label = label_of(*f);
    const std::string message = state.where(state.current_line(1)) + label + ": " + e.what();
    lua_pushlstring(L, message.data(), message.size());
  }
  return lua_error(L);
}

// print() writes to the logger, never to stdout (library code does not print).
int print_to_log(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_Buffer buffer;
  luaL_buffinit(L, &buffer);
  for (int i = 1; i <= n; ++i) {
    if (i > 1) luaL_addchar(&buffer, '\t');
    luaL_tolstring(L, i, nullptr);
    luaL_addvalue(&buffer);
  }
  luaL_pushresult(&buffer);
  std::size_t length = 0;
  const char* text = lua_tolstring(L, -1, &length);
  bool failed = false;
  try {
    const LuaState& state = LuaState::of(L);
    if (state.log()) state.log()(LogLevel::Info, std::string(text, length));
  } catch (...) {
    failed = true;
  }
  if (failed) return luaL_error(L, "print: the logger failed");
  return 0;
}

// Standard libraries a deck may use; everything that reaches files or the process is
// left out (io, os, package/require, debug) or removed from base (dofile, loadfile).
// Lua's own load() is shadowed by the deck table `load` (load.body), so no chunk, text
// or precompiled, can be loaded from inside a deck.
void open_sandbox(lua_State* L) {
  const std::pair<const char*, lua_CFunction> libs[] = {{LUA_GNAME, luaopen_base},
                                                        {LUA_MATHLIBNAME, luaopen_math},
                                                        {LUA_STRLIBNAME, luaopen_string},
                                                        {LUA_TABLIBNAME, luaopen_table}};
  for (const auto& [name, open] : libs) {
    luaL_requiref(L, name, open, 1);
    lua_pop(L, 1);
  }
  for (const char* name : {"dofile", "loadfile", "load"}) {
    lua_pushnil(L);
    lua_setglobal(L, name);
  }
  lua_pushcfunction(L, print_to_log);
  lua_setglobal(L, "print");
}

void open_deck_api(lua_State* L) {
  register_range_type(L);
  for (const auto* list : all_functions())
    for (const DeckFunction& f : *list) {
      if (lua_getglobal(L, f.table) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setglobal(L, f.table);
      }
      push_deck_function(L, f);
      lua_setfield(L, -2, f.name);
      lua_pop(L, 1);
    }
}

void set_params(lua_State* L, const std::map<std::string, std::string>& params) {
  lua_createtable(L, 0, static_cast<int>(params.size()));
  for (const auto& [key, value] : params) {
    if (lua_stringtonumber(L, value.c_str()) == 0)  // pushes the number when it parses fully
      lua_pushlstring(L, value.data(), value.size());
    lua_setfield(L, -2, key.c_str());
  }
  lua_setglobal(L, "param");
}

// Makes `b` the running builder for as long as the deck runs, on every exit path.
class RunningBuilder {
 public:
  RunningBuilder(lua_State* L, Builder* b) : L_(L) { set(b); }
  ~RunningBuilder() { set(nullptr); }
  RunningBuilder(const RunningBuilder&) = delete;
  RunningBuilder& operator=(const RunningBuilder&) = delete;

 private:
  void set(Builder* b) {
    lua_pushlightuserdata(L_, b);
    lua_rawsetp(L_, LUA_REGISTRYINDEX, &kBuilderKey);
  }
  lua_State* L_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DeckError("cannot open the deck '" + path + "': no such file or not readable");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// "examples/kirsch/deck.lua" -> "kirsch"; "runs/tunnel.lua" -> "tunnel".
std::string deck_name_of(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.filename() == "deck.lua") {
    std::error_code ec;
    const fs::path folder = fs::absolute(p, ec).parent_path().filename();
    if (!ec && !folder.empty()) return folder.string();
  }
  return p.stem().string();
}

int line_count(const std::string& text) {
  const auto n = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return std::max(1, n + (!text.empty() && text.back() != '\n' ? 1 : 0));
}

}  // namespace

Builder& Builder::of(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kBuilderKey);
  auto* b = static_cast<Builder*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  if (!b)
    fail(
        "deck functions can be called only while the deck runs, not from inside a load "
        "or range function");
  return *b;
}

void Builder::warn(const std::string& message) const {
  if (state->log()) state->log()(LogLevel::Warn, message);
}

void push_deck_function(lua_State* L, const DeckFunction& f) {
  lua_pushlightuserdata(L, const_cast<DeckFunction*>(&f));
  lua_pushcclosure(L, dispatch, 1);
}

void warn_if_after_solve(Builder& b, const std::string& function) {
  if (b.scene.stages.empty() || b.warned_after_solve) return;
  b.warned_after_solve = true;
  b.warn(b.state->where(b.line) + function + " comes after model.solve (line " +
         std::to_string(b.scene.stages.front().line) +
         "); the scene is not staged, so it applies to every stage, the earlier ones too");
}

}  // namespace detail

coupling::Scene load_deck(const std::string& path, const std::map<std::string, std::string>& params,
                          const Logger& log, const DeckLimits& limits) {
  using namespace detail;
  const std::string text = read_file(path);

  Builder b;
  b.state = std::make_shared<LuaState>(path, log, limits);
  lua_State* L = b.state->L();
  // A memory error has no position (Lua's message handler does not run for it).
  auto failed = [&](int status) {
    if (status == LUA_ERRMEM) return DeckError(path + ": the deck ran out of memory (Lua: not enough memory)");
    return DeckError(b.state->full_message(lua_tostring(L, -1)));
  };
  open_sandbox(L);
  open_deck_api(L);
  set_params(L, params);

  const std::string chunk = "@" + path;
  lua_pushcfunction(L, message_handler);
  if (const int status = luaL_loadbufferx(L, text.data(), text.size(), chunk.c_str(), "t"); status != LUA_OK)
    throw failed(status);
  {
    RunningBuilder running(L, &b);
    if (const int status = lua_pcall(L, 0, 0, 1); status != LUA_OK) throw failed(status);
  }
  lua_settop(L, 0);
  check_complete(b, line_count(text));

  b.scene.deck_path = path;
  b.scene.deck_name = deck_name_of(path);
  b.scene.deck_text = text;
  // The state lives on for the functions the scene keeps; drop the deck's garbage now.
  b.ranges.clear();
  lua_gc(L, LUA_GCCOLLECT);
  return std::move(b.scene);
}

std::vector<std::string> deck_function_names() {
  std::vector<std::string> names;
  for (const auto* list : detail::all_functions())
    for (const auto& f : *list) names.push_back(std::string(f.table) + "." + f.name);
  return names;
}

}  // namespace nmmkit::io
