// The sandbox: its state, evaluations, errors and restricted library (the rules are in
// README.md). Lua raises errors with longjmp, so no function here that Lua can unwind
// through holds a C++ object with a destructor while it calls into Lua.
#include "perception/lua_sandbox.h"

#include <lua.hpp>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace spbd::perception {
namespace {

constexpr int kHookPeriod = 1000;            // instructions between budget checks
constexpr size_t kBytesPerInstruction = 32;  // allocation charged to the budget
constexpr lua_Integer kRandomSeed = 0;       // math.random starts as after math.randomseed(0)
// How many frames a message handler looks through for the position Lua put before a
// message: error(message, level) names a frame a few levels up, and the walk must stay
// short when the stack is a hundred thousand frames deep.
constexpr int kFramesSearched = 32;

// The error a tripped limit raises, recognised by pcall and xpcall. A light userdata:
// pushing it allocates nothing, which matters when memory is what ran out.
char trip_sentinel;

[[noreturn]] void raise_trip(lua_State* L) {
  lua_pushlightuserdata(L, &trip_sentinel);
  lua_error(L);
  std::abort();  // lua_error does not return
}

struct Place {
  std::string file;
  int line = 0;
};

// The innermost Lua function on the stack and its current line: where the user's code
// was when it failed, even when a C function or the hook raised the error.
Place innermost_lua_function(lua_State* L) {
  lua_Debug ar;
  for (int level = 0; lua_getstack(L, level, &ar); ++level) {
    lua_getinfo(L, "Sl", &ar);
    if (*ar.what == 'C') continue;
    // "@file" and "=name" are names; any other source is the text of a string chunk.
    const bool named = *ar.source == '@' || *ar.source == '=';
    return {named ? std::string(ar.source + 1) : std::string(ar.short_src), std::max(ar.currentline, 0)};
  }
  return {};
}

// Length of the "source:line: " prefix Lua writes before a message raised in `source`
// (luaG_addinfo's "%s:%d: "), or 0 when the message does not start with one.
size_t position_prefix(std::string_view message, std::string_view source, int* line = nullptr) {
  if (message.size() <= source.size() || !message.starts_with(source) || message[source.size()] != ':') return 0;
  const char* end = message.data() + message.size();
  int number = 0;
  auto [after, ec] = std::from_chars(message.data() + source.size() + 1, end, number);
  if (ec != std::errc() || end - after < 2 || after[0] != ':' || after[1] != ' ') return 0;
  if (line) *line = number;
  return static_cast<size_t>(after + 2 - message.data());
}

// What Lua calls the chunk "@file" in messages (luaO_chunkid): the name, or "..." and
// the end of the name when it is longer than LUA_IDSIZE allows.
std::string short_source(std::string_view file) {
  constexpr size_t kRoom = LUA_IDSIZE - 1;  // less the terminating zero
  if (file.size() <= kRoom) return std::string(file);
  return "..." + std::string(file.substr(file.size() - (kRoom - 3)));
}

// The message without the position Lua put before it, when that names one of the Lua
// functions on the stack (error(message, 2) names the caller, not the innermost).
std::string_view strip_position(lua_State* L, std::string_view message) {
  lua_Debug ar;
  for (int level = 0; level < kFramesSearched && lua_getstack(L, level, &ar); ++level) {
    lua_getinfo(L, "S", &ar);
    if (*ar.what == 'C') continue;
    if (size_t prefix = position_prefix(message, ar.short_src)) return message.substr(prefix);
  }
  return message;
}

// ---- Library functions that need nothing of the sandbox ----

// Calls the wrapped function (upvalue 1) with this call's arguments, returning its results.
int call_original(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// Lua's setmetatable, less __gc: finalizers run with debug hooks off (lgc.c, GCTM), so
// no budget could stop one. Lua marks an object for finalization only if its metatable
// has __gc when it is set, so a __gc added later never runs.
int setmetatable(lua_State* L) {
  const int type = lua_type(L, 2);
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_argexpected(L, type == LUA_TNIL || type == LUA_TTABLE, 2, "nil or table");
  if (type == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    if (lua_rawget(L, 2) != LUA_TNIL) return luaL_error(L, "__gc metamethods are not allowed in the sandbox");
    lua_pop(L, 1);
  }
  if (luaL_getmetafield(L, 1, "__metatable") != LUA_TNIL) return luaL_error(L, "cannot change a protected metatable");
  lua_settop(L, 2);
  lua_setmetatable(L, 1);
  return 1;
}

// Only "count": the other options stop, restart or retune the collector, which the
// sandbox's memory caps rely on.
int collectgarbage(lua_State* L) {
  const char* option = luaL_optstring(L, 1, "collect");
  if (std::strcmp(option, "count") != 0)
    return luaL_error(L, "collectgarbage(\"%s\") is not available in the sandbox, only \"count\"", option);
  lua_pushnumber(L, lua_gc(L, LUA_GCCOUNT) + lua_gc(L, LUA_GCCOUNTB) / 1024.0);
  return 1;
}

// With no argument, Lua seeds from the time and an address; the sandbox stays
// deterministic with its fixed seed.
int randomseed(lua_State* L) {
  if (lua_gettop(L) == 0) lua_pushinteger(L, kRandomSeed);
  return call_original(L);
}

// ---- What C functions' loops cost ----
//
// Some library functions loop in C as many times as their arguments say, whatever the
// data: string.rep("", n), table.move({}, 1, n, 1), or table.concat over a table whose
// __index is a C function. The hook never sees those loops, so the sandbox charges one
// instruction per step before calling them.

// Steps from first to last, inclusive (saturating: a full integer range is 2^64).
unsigned long long span(lua_Integer first, lua_Integer last) {
  if (last < first) return 0;
  const auto steps = static_cast<lua_Unsigned>(last) - static_cast<lua_Unsigned>(first);
  return steps == std::numeric_limits<lua_Unsigned>::max() ? steps : steps + 1;
}

// #t of argument 1 without calling __len: a __len that answers differently the second
// time, when the real function asks, would make the charge a lie, so it is refused.
unsigned long long raw_length(lua_State* L, const char* name) {
  if (lua_type(L, 1) != LUA_TTABLE) return 0;  // the function itself reports what is wrong
  if (luaL_getmetafield(L, 1, "__len") != LUA_TNIL)
    luaL_error(L, "table.%s: a table with a __len metamethod is not supported in the sandbox", name);
  return lua_rawlen(L, 1);
}

// t[i..j], i and j the arguments at `first` and `first + 1`, defaulting to 1 and #t.
unsigned long long range_cost(lua_State* L, const char* name, int first) {
  int first_ok = 1, last_ok = 1;
  const lua_Integer i = lua_isnoneornil(L, first) ? 1 : lua_tointegerx(L, first, &first_ok);
  const lua_Integer j = lua_isnoneornil(L, first + 1) ? static_cast<lua_Integer>(raw_length(L, name))
                                                      : lua_tointegerx(L, first + 1, &last_ok);
  return first_ok && last_ok ? span(i, j) : 0;  // not integers: the function reports it
}

// string.rep(s, n, sep) copies nothing when s and sep are empty, but still loops n times.
unsigned long long rep_cost(lua_State* L, const char*) {
  const bool empty = lua_type(L, 1) == LUA_TSTRING && lua_rawlen(L, 1) == 0 &&
                     (lua_isnoneornil(L, 3) || (lua_type(L, 3) == LUA_TSTRING && lua_rawlen(L, 3) == 0));
  int ok = 0;
  const lua_Integer n = lua_tointegerx(L, 2, &ok);
  return empty && ok && n > 0 ? static_cast<unsigned long long>(n) : 0;
}

unsigned long long concat_cost(lua_State* L, const char* name) { return range_cost(L, name, 3); }
unsigned long long unpack_cost(lua_State* L, const char* name) { return range_cost(L, name, 2); }
unsigned long long length_cost(lua_State* L, const char* name) { return raw_length(L, name); }

unsigned long long move_cost(lua_State* L, const char*) {
  int first_ok = 0, last_ok = 0;
  const lua_Integer first = lua_tointegerx(L, 2, &first_ok);
  const lua_Integer last = lua_tointegerx(L, 3, &last_ok);
  return first_ok && last_ok ? span(first, last) : 0;
}

unsigned long long sort_cost(lua_State* L, const char* name) {
  const unsigned long long n = raw_length(L, name);
  return n * static_cast<unsigned long long>(std::bit_width(n));  // comparisons, about
}

struct Charged {
  const char* library;
  const char* name;
  unsigned long long (*cost)(lua_State*, const char* name);
};

constexpr Charged kCharged[] = {
    {"string", "rep", rep_cost},         {"table", "concat", concat_cost}, {"table", "unpack", unpack_cost},
    {"table", "insert", length_cost},    {"table", "remove", length_cost}, {"table", "move", move_cost},
    {"table", "sort", sort_cost},
};

// ---- Building the library ----

// A new table on the stack with the fields of the table at `index`.
void push_copy(lua_State* L, int index) {
  index = lua_absindex(L, index);
  lua_newtable(L);
  lua_pushnil(L);
  while (lua_next(L, index)) {
    lua_pushvalue(L, -2);
    lua_insert(L, -2);
    lua_settable(L, -4);
  }
}

// Opens a standard library as luaL_openlibs does, but the global is a copy to change:
// the original stays in the registry's _LOADED, out of Lua's reach, where luaL_argerror
// finds the names of the functions wrappers call ("bad argument #2 to 'table.insert'").
void open_copy(lua_State* L, const char* name, lua_CFunction open) {
  luaL_requiref(L, name, open, 0);
  push_copy(L, -1);
  lua_setglobal(L, name);
  lua_pop(L, 1);
}

// Sets library.name to the value on the top of the stack, popping it.
void set_field(lua_State* L, const char* library, const char* name) {
  lua_getglobal(L, library);
  lua_rotate(L, -2, 1);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

// Replaces library.name by a C closure of `function` over the original and `extra`.
void wrap(lua_State* L, const char* library, const char* name, lua_CFunction function, int extra) {
  lua_getglobal(L, library);
  lua_getfield(L, -1, name);
  lua_pushinteger(L, extra);
  lua_pushcclosure(L, function, 2);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

// Strings share one metatable, whose __index is how ("").x finds string functions. It
// gets its own copy of the sandbox's string table, so that changing the global `string`
// changes no string's methods, and __metatable hides it (getmetatable("") is false).
void protect_string_metatable(lua_State* L) {
  lua_pushliteral(L, "");
  lua_getmetatable(L, -1);
  lua_getglobal(L, LUA_STRLIBNAME);
  push_copy(L, -1);
  lua_setfield(L, -3, "__index");
  lua_pop(L, 1);
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 2);
}

}  // namespace

std::string LuaError::text() const {
  if (file.empty()) return message;
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}

// What Lua calls back that needs the sandbox itself.
struct LuaSandbox::Callbacks {
  static LuaSandbox& of(lua_State* L) { return **static_cast<LuaSandbox**>(lua_getextraspace(L)); }

  // Counts every byte and refuses growth past the cap (Lua assumes that shrinking never
  // fails). On a refusal Lua collects garbage, tries once more, then raises a memory error.
  static void* allocate(void* ud, void* block, size_t old_size, size_t new_size) noexcept {
    auto& self = *static_cast<LuaSandbox*>(ud);
    const size_t old = block ? old_size : 0;  // with no block, old_size tells the kind of object
    if (new_size == 0) {
      std::free(block);
      self.in_use_ -= old;
      return nullptr;
    }
    if (new_size > old && !self.admit(new_size - old)) return nullptr;
    void* moved = std::realloc(block, new_size);
    if (!moved) return new_size <= old ? block : nullptr;
    self.in_use_ = self.in_use_ - old + new_size;
    return moved;
  }

  // Every 1,000 instructions; after a trip, every instruction, so that nothing the user
  // wrote (a pcall in a loop, an xpcall handler, a __close) gets to run on.
  static void count_hook(lua_State* L, lua_Debug*) {
    LuaSandbox& self = of(L);
    if (self.trip_ == Trip::None) {
      self.work_ += kHookPeriod;
      if (!self.over_budget()) return;
      self.trip_on_budget(L);
    }
    raise_trip(L);
  }

  // lua_pcall's handler for run() and call(): notes where the error happened while the
  // stack is still there. (Lua calls no handler for memory errors: see note_refusal.)
  static int message_handler(lua_State* L) {
    LuaSandbox& self = of(L);
    if (self.trip_ != Trip::None) return 1;  // the trip noted its own place
    const char* text = describe_error(L);
    self.note_error(L, text, luaL_typename(L, 1));
    return 1;
  }

  // The error object as text, as lua.c's handler has it: a string or number as it is,
  // what __tostring makes of it if it has one (user code, under the budget); else nullptr.
  static const char* describe_error(lua_State* L) {
    if (lua_type(L, 1) == LUA_TSTRING || lua_type(L, 1) == LUA_TNUMBER) return lua_tostring(L, 1);
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return lua_tostring(L, -1);
    return nullptr;
  }

  static int panic(lua_State* L) {
    const char* message = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "(not a string)";
    std::fprintf(stderr, "spbd: Lua error outside LuaSandbox::run and call, aborting: %s\n", message);
    return 0;  // Lua aborts
  }

  // pcall and xpcall as Lua has them, except that a tripped limit goes on up: the user's
  // code may not catch it.
  static int pcall(lua_State* L) {
    luaL_checkany(L, 1);
    lua_pushboolean(L, 1);
    lua_insert(L, 1);
    return finish_pcall(L, lua_pcall(L, lua_gettop(L) - 2, LUA_MULTRET, 0), 0);
  }

  static int xpcall(lua_State* L) {
    const int n = lua_gettop(L);
    luaL_checktype(L, 2, LUA_TFUNCTION);
    lua_pushvalue(L, 2);
    lua_pushcclosure(L, guarded_handler, 1);
    lua_replace(L, 2);
    lua_pushboolean(L, 1);
    lua_pushvalue(L, 1);
    lua_rotate(L, 3, 2);  // true and the function below the arguments
    return finish_pcall(L, lua_pcall(L, n - 2, LUA_MULTRET, 2), 2);
  }

  // xpcall's handler around the user's: once a limit has tripped, the user's is skipped.
  static int guarded_handler(lua_State* L) {
    if (of(L).trip_ != Trip::None) return 1;
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, 1);
    return 1;
  }

  static int finish_pcall(lua_State* L, int status, int extra) {
    LuaSandbox& self = of(L);
    if (status == LUA_ERRMEM && self.trip_ == Trip::None) self.trip_on_memory(L);
    if (self.trip_ != Trip::None) raise_trip(L);
    if (status == LUA_OK) return lua_gettop(L) - extra;
    lua_pushboolean(L, 0);
    lua_pushvalue(L, -2);
    return 2;
  }

  // load(chunk [, chunkname [, mode [, env]]]) for strings alone, compiled as text
  // whatever the mode says. A reader function could feed the compiler without end and
  // with no instruction run; a string costs one instruction per byte.
  static int load(lua_State* L) {
    luaL_argexpected(L, lua_type(L, 1) == LUA_TSTRING, 1, "string");
    size_t size = 0;
    const char* text = lua_tolstring(L, 1, &size);
    const char* chunkname = luaL_optstring(L, 2, text);
    const bool has_env = !lua_isnone(L, 4);
    of(L).charge(L, size);
    const int status = luaL_loadbufferx(L, text, size, chunkname, "t");
    if (status == LUA_ERRMEM) {  // a memory error, caught by lua_load: pass it on
      of(L).trip_on_memory(L);
      raise_trip(L);
    }
    if (status != LUA_OK) {
      luaL_pushfail(L);
      lua_insert(L, -2);
      return 2;  // nil and the message, as Lua's load
    }
    if (has_env) {
      lua_pushvalue(L, 4);
      if (!lua_setupvalue(L, -2, 1)) lua_pop(L, 1);
    }
    return 1;
  }

  // print as Lua has it, to the host's sink: the arguments through tostring, tab apart.
  static int print(lua_State* L) {
    const int n = lua_gettop(L);
    luaL_Buffer line;
    luaL_buffinit(L, &line);
    for (int i = 1; i <= n; ++i) {
      if (i > 1) luaL_addchar(&line, '\t');
      luaL_tolstring(L, i, nullptr);
      luaL_addvalue(&line);
    }
    luaL_pushresult(&line);
    size_t size = 0;
    const char* text = lua_tolstring(L, -1, &size);
    if (!emit(of(L), {text, size})) return luaL_error(L, "print: the host's sink failed");
    return 0;
  }

  static bool emit(LuaSandbox& self, std::string_view line) noexcept {
    try {
      if (self.print_) self.print_(line);
      return true;
    } catch (...) {
      return false;
    }
  }

  // string.find(s, text [, init [, plain]]) without patterns: the search Lua makes for a
  // plain find, in linear time (glibc's memmem; Lua's own is quadratic at worst). A
  // pattern is an error rather than a literal, so that no one's pattern silently fails.
  static int find(lua_State* L) {
    size_t size = 0, text_size = 0;
    const char* s = luaL_checklstring(L, 1, &size);
    const char* text = luaL_checklstring(L, 2, &text_size);
    const lua_Integer init = luaL_optinteger(L, 3, 1);
    // Lua's posrelatI: 1-based, negative from the end, clamped at the start.
    const size_t start = init > 0 ? static_cast<size_t>(init) - 1
                         : init == 0 || -init > static_cast<lua_Integer>(size) ? 0
                                                                               : size - static_cast<size_t>(-init);
    if (!lua_toboolean(L, 4) && std::string_view(text, text_size).find_first_of("^$*+?.([%-") != std::string_view::npos)
      return luaL_error(L, "string.find: Lua patterns are not available in the sandbox; pass plain = true");
    const void* found = nullptr;
    if (start <= size) {
      of(L).charge(L, (size - start) / kBytesPerInstruction);
      found = memmem(s + start, size - start, text, text_size);
    }
    if (!found) {
      luaL_pushfail(L);
      return 1;
    }
    const lua_Integer at = static_cast<const char*>(found) - s;
    lua_pushinteger(L, at + 1);
    lua_pushinteger(L, at + static_cast<lua_Integer>(text_size));
    return 2;
  }

  // A C loop charged before it runs (kCharged[upvalue 2] says what it costs).
  static int charged(lua_State* L) {
    const Charged& function = kCharged[lua_tointeger(L, lua_upvalueindex(2))];
    of(L).charge(L, function.cost(L, function.name));
    return call_original(L);
  }

  // Base (less dofile and loadfile), string (less dump and patterns), table, math and
  // utf8; no io, os, package, debug or coroutine.
  static int open_library(lua_State* L) {
    luaL_requiref(L, LUA_GNAME, luaopen_base, 1);
    lua_pop(L, 1);
    static constexpr luaL_Reg kLibraries[] = {{LUA_STRLIBNAME, luaopen_string},
                                               {LUA_TABLIBNAME, luaopen_table},
                                               {LUA_MATHLIBNAME, luaopen_math},
                                               {LUA_UTF8LIBNAME, luaopen_utf8}};
    for (const luaL_Reg& library : kLibraries) open_copy(L, library.name, library.func);
    remove_and_replace(L);
    for (int i = 0; i < static_cast<int>(std::size(kCharged)); ++i)
      wrap(L, kCharged[i].library, kCharged[i].name, charged, i);
    wrap(L, LUA_MATHLIBNAME, "randomseed", randomseed, 0);
    protect_string_metatable(L);
    lua_getglobal(L, LUA_MATHLIBNAME);
    lua_getfield(L, -1, "randomseed");
    lua_call(L, 0, 0);
    lua_pop(L, 1);
    return 0;
  }

  static void remove_and_replace(lua_State* L) {
    struct Field {
      const char* library;
      const char* name;
      lua_CFunction function;  // nullptr: removed
    };
    static constexpr Field kFields[] = {
        {LUA_GNAME, "dofile", nullptr},   {LUA_GNAME, "loadfile", nullptr},
        {LUA_GNAME, "load", load},        {LUA_GNAME, "print", print},
        {LUA_GNAME, "pcall", pcall},      {LUA_GNAME, "xpcall", xpcall},
        {LUA_GNAME, "setmetatable", setmetatable}, {LUA_GNAME, "collectgarbage", collectgarbage},
        {"string", "dump", nullptr},      {"string", "match", nullptr},
        {"string", "gmatch", nullptr},    {"string", "gsub", nullptr},
        {"string", "find", find},
    };
    for (const Field& field : kFields) {
      if (field.function)
        lua_pushcfunction(L, field.function);
      else
        lua_pushnil(L);
      set_field(L, field.library, field.name);
    }
  }
};

LuaSandbox::LuaSandbox(SandboxLimits limits) : limits_(limits) {
  L_ = lua_newstate(Callbacks::allocate, this);
  if (!L_) throw std::runtime_error("cannot create a Lua state: not enough memory");
  *static_cast<LuaSandbox**>(lua_getextraspace(L_)) = this;
  lua_atpanic(L_, Callbacks::panic);
  lua_pushcfunction(L_, Callbacks::open_library);
  if (lua_pcall(L_, 0, 0, 0) != LUA_OK) {
    std::string message = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : "not enough memory";
    lua_close(L_);
    throw std::runtime_error("cannot open the Lua sandbox's library: " + message);
  }
}

LuaSandbox::~LuaSandbox() { lua_close(L_); }

lua_State* LuaSandbox::state() const { return L_; }

size_t LuaSandbox::memory_in_use() const { return in_use_; }

void LuaSandbox::on_print(std::function<void(std::string_view)> sink) { print_ = std::move(sink); }

std::optional<LuaError> LuaSandbox::run(std::string_view text, std::string_view file) {
  begin_evaluation();
  const std::string chunkname = "@" + std::string(file);
  const int status = luaL_loadbufferx(L_, text.data(), text.size(), chunkname.c_str(), "t");
  std::optional<LuaError> error = status == LUA_OK ? evaluate(0, 0) : load_error(status, file);
  end_evaluation();
  return error;
}

std::optional<LuaError> LuaSandbox::call(int nargs, int nresults) {
  if (nargs < 0 || lua_gettop(L_) <= nargs) throw std::logic_error("LuaSandbox::call: no function below the arguments");
  begin_evaluation();
  std::optional<LuaError> error = evaluate(nargs, nresults);
  end_evaluation();
  return error;
}

void LuaSandbox::begin_evaluation() {
  if (depth_++ > 0) return;  // nested: the evaluation around it goes on
  work_ = 0;
  allocated_ = 0;
  trip_ = Trip::None;
  error_ = {};
  refusal_ = {};
  const size_t room = limits_.total_memory > in_use_ ? limits_.total_memory - in_use_ : 0;
  evaluation_cap_ = in_use_ + std::min(limits_.evaluation_memory, room);
  lua_sethook(L_, Callbacks::count_hook, LUA_MASKCOUNT, kHookPeriod);
}

void LuaSandbox::end_evaluation() {
  if (--depth_ > 0) return;
  lua_sethook(L_, nullptr, 0, 0);
  // The failed evaluation's garbage would count in the next one's baseline until the
  // collector came round to it. (No user finalizer runs here: __gc is refused.)
  if (trip_ == Trip::Memory) lua_gc(L_, LUA_GCCOLLECT);
}

std::optional<LuaError> LuaSandbox::evaluate(int nargs, int nresults) {
  const int function = lua_gettop(L_) - nargs;
  if (!lua_checkstack(L_, 1)) {
    lua_settop(L_, function - 1);
    return LuaError{"", 0, "not enough memory (no stack for the call)", LuaError::Kind::Memory};
  }
  lua_pushcfunction(L_, Callbacks::message_handler);
  lua_insert(L_, function);
  const int status = lua_pcall(L_, nargs, nresults, function);
  lua_remove(L_, function);
  if (status == LUA_OK) return std::nullopt;
  if (status == LUA_ERRMEM && trip_ == Trip::None) trip_on_memory(L_);
  LuaError error = error_;
  // The handler or the trip noted the error; when neither could (an error in error
  // handling), the error object is all there is.
  if (error.message.empty() && lua_type(L_, -1) == LUA_TSTRING) error.message = lua_tostring(L_, -1);
  lua_pop(L_, 1);
  return error;
}

// A chunk that did not compile: the compiler's "file:line: message", or a memory error.
LuaError LuaSandbox::load_error(int status, std::string_view file) {
  LuaError error{std::string(file), 0, lua_tostring(L_, -1), LuaError::Kind::Syntax};
  lua_pop(L_, 1);
  if (status == LUA_ERRMEM) {
    error.kind = LuaError::Kind::Memory;
    if (!refusal_.message.empty()) error.message = refusal_.message;
    return error;
  }
  if (size_t prefix = position_prefix(error.message, short_source(file), &error.line)) error.message.erase(0, prefix);
  return error;
}

// The allocator's check: may the state grow by `growth` bytes now?
bool LuaSandbox::admit(size_t growth) noexcept {
  const size_t cap = depth_ > 0 ? evaluation_cap_ : limits_.total_memory;
  if (in_use_ >= cap || growth > cap - in_use_) {
    note_refusal(cap);
    return false;
  }
  if (depth_ == 0) return true;
  allocated_ += growth;
  // Stop at the next instruction rather than up to 999 instructions of allocations later.
  if (trip_ == Trip::None && over_budget()) lua_sethook(L_, Callbacks::count_hook, LUA_MASKCOUNT, 1);
  return true;
}

bool LuaSandbox::over_budget() const {
  return work_ > limits_.instructions - static_cast<long>(allocated_ / kBytesPerInstruction);
}

void LuaSandbox::charge(lua_State* L, unsigned long long cost) {
  if (depth_ == 0) return;
  const auto room = static_cast<unsigned long long>(std::numeric_limits<long>::max() - work_);
  work_ += static_cast<long>(std::min(cost, room));
  if (!over_budget()) return;
  if (trip_ == Trip::None) trip_on_budget(L);
  raise_trip(L);
}

void LuaSandbox::trip(Trip trip, LuaError error) noexcept {
  trip_ = trip;
  error_ = std::move(error);
  lua_sethook(L_, Callbacks::count_hook, LUA_MASKCOUNT, 1);
}

void LuaSandbox::trip_on_budget(lua_State* L) noexcept {
  try {
    Place place = innermost_lua_function(L);
    std::string message = "instruction budget of " + std::to_string(limits_.instructions) + " exceeded";
    trip(Trip::Budget, {std::move(place.file), place.line, std::move(message), LuaError::Kind::Budget});
  } catch (...) {
    trip(Trip::Budget, {"", 0, "", LuaError::Kind::Budget});
  }
}

// After a memory error, which Lua raises without calling a message handler: the place
// is the one the allocator noted when it refused.
void LuaSandbox::trip_on_memory(lua_State* L) noexcept {
  try {
    LuaError error = refusal_;
    if (error.message.empty()) {  // the system ran out, not the sandbox
      Place place = innermost_lua_function(L);
      error = {std::move(place.file), place.line, "not enough memory", LuaError::Kind::Memory};
    }
    trip(Trip::Memory, std::move(error));
  } catch (...) {
    trip(Trip::Memory, {"", 0, "", LuaError::Kind::Memory});
  }
}

// In the allocator: the stack is whole (Lua saves the instruction pointer before
// anything that can allocate), and reading it allocates nothing. Lua may yet succeed
// after collecting garbage, so this is noted, not tripped.
void LuaSandbox::note_refusal(size_t cap) noexcept {
  if (depth_ == 0) return;
  try {
    const bool whole_state = cap == limits_.total_memory;
    Place place = innermost_lua_function(L_);
    std::string message = whole_state ? "not enough memory (the state may hold " + std::to_string(cap) + " bytes)"
                                      : "not enough memory (an evaluation may allocate " +
                                            std::to_string(limits_.evaluation_memory) + " bytes)";
    refusal_ = {std::move(place.file), place.line, std::move(message), LuaError::Kind::Memory};
  } catch (...) {
  }
}

void LuaSandbox::note_error(lua_State* L, const char* text, const char* type_name) noexcept {
  try {
    Place place = innermost_lua_function(L);
    std::string message =
        text ? std::string(strip_position(L, text)) : "(error object is a " + std::string(type_name) + " value)";
    error_ = {std::move(place.file), place.line, std::move(message), LuaError::Kind::Runtime};
  } catch (...) {
  }
}

}  // namespace spbd::perception
