// A Lua 5.4 state in which user code (predicate models) runs with no way out: a
// restricted library, an instruction budget and memory caps per evaluation, and errors
// that name the user's file and line. The rules are in this folder's README.md.
//
// One sandbox is one state, used by one thread at a time. The host reaches the state
// through state() to push functions and values and read results, but runs Lua code only
// through run() and call(): outside them no budget applies and a Lua error aborts.
// C functions the host registers run inside evaluations, so they must raise errors with
// lua_error / luaL_error, never throw C++ exceptions, and hold no C++ object with a
// destructor across a Lua API call that can raise.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

struct lua_State;

namespace spbd::perception {

struct SandboxLimits {
  // Lua VM instructions per evaluation (checked every 1,000). Work that C functions do
  // for Lua code is charged to it too: 1 per 32 bytes allocated, per element a table
  // function visits, per byte load() compiles (see README.md).
  long instructions = 2'000'000;
  size_t evaluation_memory = 16 << 20;  // bytes an evaluation may allocate beyond what was in use when it began
  size_t total_memory = 256 << 20;      // the whole state, ever
};

struct LuaError {
  std::string file;     // chunk name of the innermost Lua function where it happened, e.g. "stdlib/models/at.lua"; "" if none
  int line = 0;         // its current line; 0 if unknown
  std::string message;  // without the "file:line:" prefix Lua adds, e.g. "attempt to index a nil value (local 'frame')"
  enum class Kind { Runtime, Syntax, Budget, Memory } kind = Kind::Runtime;
  // "file:line: message"; "file: message" when the line is unknown; just the message
  // when the file is empty.
  std::string text() const;
};

class LuaSandbox {
 public:
  explicit LuaSandbox(SandboxLimits limits = {});  // throws std::runtime_error if the state cannot be made
  ~LuaSandbox();
  LuaSandbox(const LuaSandbox&) = delete;
  LuaSandbox& operator=(const LuaSandbox&) = delete;

  lua_State* state() const;
  // Compiles and runs a text chunk (binary chunks refused) in the sandbox's global
  // table, named `file` (chunkname "@file"). Counts as one evaluation.
  std::optional<LuaError> run(std::string_view text, std::string_view file);
  // Calls the function below `nargs` arguments on the stack, as lua_pcall(nargs,
  // nresults) does, as one evaluation with fresh budgets; on error leaves nothing of the
  // call on the stack and returns the error. Called again from a C function inside an
  // evaluation, it shares that evaluation's budgets instead.
  std::optional<LuaError> call(int nargs, int nresults);
  size_t memory_in_use() const;
  // Where `print` in user code goes (default: nowhere); one call per print, the line
  // without its newline. The sink must not throw (if it does, print raises a Lua error).
  void on_print(std::function<void(std::string_view)> sink);

 private:
  struct Callbacks;  // what Lua calls back: the allocator, the hook, handlers, the library
  friend struct Callbacks;
  enum class Trip { None, Budget, Memory };

  void begin_evaluation();
  void end_evaluation();
  std::optional<LuaError> evaluate(int nargs, int nresults);
  LuaError load_error(int status, std::string_view file);
  bool admit(size_t growth) noexcept;
  bool over_budget() const;
  void charge(lua_State* L, unsigned long long cost);
  void trip(Trip trip, LuaError error) noexcept;
  void trip_on_budget(lua_State* L) noexcept;
  void trip_on_memory(lua_State* L) noexcept;
  void note_refusal(size_t cap) noexcept;
  void note_error(lua_State* L, const char* text, const char* type_name) noexcept;

  SandboxLimits limits_;
  lua_State* L_ = nullptr;
  std::function<void(std::string_view)> print_;
  size_t in_use_ = 0;           // bytes the state holds now
  size_t evaluation_cap_ = 0;   // what in_use_ may reach during this evaluation
  long work_ = 0;               // instructions run and C work charged, this evaluation
  size_t allocated_ = 0;        // bytes allocated, this evaluation
  int depth_ = 0;               // evaluations under way (nested through host C functions)
  Trip trip_ = Trip::None;      // which limit this evaluation has run into
  LuaError error_;              // this evaluation's error, as it was noted where it happened
  LuaError refusal_;            // the last allocation refused: a memory error, if Lua raises one
};

}  // namespace spbd::perception
