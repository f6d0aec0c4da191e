// Unit tests of the Lua sandbox: each tries a way out, a runaway or a bomb for real and
// checks what came of it; then errors' places, budgets per call, print, determinism,
// and how long a sandbox takes to make.
#include "perception/lua_sandbox.h"

#include <gtest/gtest.h>
#include <lua.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "perception/standard_models.h"

namespace spbd::perception {
namespace {

using Kind = LuaError::Kind;
using Clock = std::chrono::steady_clock;

// The value of a Lua expression in the sandbox, through tostring; or "error: ...".
std::string value(LuaSandbox& box, const std::string& expression) {
  if (auto error = box.run("__value = tostring(" + expression + ")", "value.lua")) return "error: " + error->text();
  lua_getglobal(box.state(), "__value");
  std::string text = lua_tostring(box.state(), -1);
  lua_pop(box.state(), 1);
  return text;
}

// Runs `code` as file `file`, which must fail; returns the error.
LuaError failure(LuaSandbox& box, const std::string& code, const std::string& file = "test.lua") {
  std::optional<LuaError> error = box.run(code, file);
  if (!error) {
    ADD_FAILURE() << "ran without error: " << code;
    return {};
  }
  return *error;
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// A function compiled to bytecode by plain Lua, outside any sandbox.
std::string bytecode_of(const char* code) {
  lua_State* L = luaL_newstate();
  EXPECT_EQ(luaL_loadstring(L, code), LUA_OK);
  std::string bytes;
  auto append = [](lua_State*, const void* data, size_t size, void* out) {
    static_cast<std::string*>(out)->append(static_cast<const char*>(data), size);
    return 0;
  };
  lua_dump(L, append, &bytes, 0);
  lua_close(L);
  return bytes;
}

void set_global(LuaSandbox& box, const char* name, const std::string& bytes) {
  lua_pushlstring(box.state(), bytes.data(), bytes.size());
  lua_setglobal(box.state(), name);
}

// ---- Ways out ----

TEST(LuaSandboxEscape, TheDangerousLibrariesAndFunctionsAreAbsent) {
  LuaSandbox box;
  for (const char* name : {"io", "os", "package", "debug", "coroutine", "require", "dofile", "loadfile",
                           "string.dump", "string.match", "string.gmatch", "string.gsub"})
    EXPECT_EQ(value(box, name), "nil") << name;
  for (const char* name : {"string.format", "table.concat", "math.floor", "utf8.char", "pcall", "rawget", "rawset",
                           "rawequal", "rawlen", "getmetatable", "setmetatable", "load", "select", "next"})
    EXPECT_EQ(value(box, "type(" + std::string(name) + ")"), "function") << name;
  EXPECT_FALSE(box.run("warn('@on') warn('to no one')", "warn.lua"));  // the state has no warning function
}

TEST(LuaSandboxEscape, EachAttemptFailsWithTheUsersLine) {
  LuaSandbox box;
  const struct {
    const char* code;
    const char* message;
  } attempts[] = {
      {"local f = io.open('/etc/passwd')", "attempt to index a nil value (global 'io')"},
      {"os.execute('touch /tmp/spbd_sandbox_escaped')", "attempt to index a nil value (global 'os')"},
      {"os.exit(3)", "attempt to index a nil value (global 'os')"},
      {"require 'x'", "attempt to call a nil value (global 'require')"},
      {"package.loadlib('libc.so.6', 'system')", "attempt to index a nil value (global 'package')"},
      {"dofile('/etc/passwd')", "attempt to call a nil value (global 'dofile')"},
      {"loadfile('/etc/passwd')", "attempt to call a nil value (global 'loadfile')"},
      {"debug.sethook()", "attempt to index a nil value (global 'debug')"},
      {"local r = debug.getregistry()", "attempt to index a nil value (global 'debug')"},
      {"local b = string.dump(print)", "attempt to call a nil value (field 'dump')"},
      {"local b = ('').dump(print)", "attempt to call a nil value (field 'dump')"},
      {"coroutine.wrap(print)", "attempt to index a nil value (global 'coroutine')"},
  };
  for (const auto& attempt : attempts) {
    LuaError error = failure(box, std::string("local x = 1\n") + attempt.code, "escape.lua");
    EXPECT_EQ(error.kind, Kind::Runtime) << attempt.code;
    EXPECT_EQ(error.text(), std::string("escape.lua:2: ") + attempt.message) << attempt.code;
  }
}

TEST(LuaSandboxEscape, BinaryChunksAreRefusedByRunAndByLoad) {
  LuaSandbox box;
  const std::string bytes = bytecode_of("return 42");
  ASSERT_EQ(bytes.substr(0, 4), "\x1bLua");
  LuaError error = failure(box, bytes, "binary.luac");
  EXPECT_EQ(error.kind, Kind::Syntax);
  EXPECT_EQ(error.text(), "binary.luac: attempt to load a binary chunk (mode is 't')");

  set_global(box, "bytes", bytes);
  EXPECT_EQ(value(box, "select(2, load(bytes))"), "attempt to load a binary chunk (mode is 't')");
  EXPECT_EQ(value(box, "select(2, load(bytes, 'b', 'b'))"), "attempt to load a binary chunk (mode is 't')");
  EXPECT_EQ(value(box, "select(2, load('\\27Lua\\x54\\0'))"), "attempt to load a binary chunk (mode is 't')");
  EXPECT_EQ(value(box, "load(bytes)"), "nil");
}

TEST(LuaSandboxEscape, LoadTakesTextIntoTheSandboxOrAGivenTable) {
  LuaSandbox box;
  ASSERT_FALSE(box.run("x = 'global'", "setup.lua"));
  EXPECT_EQ(value(box, "load('return x')()"), "global");
  EXPECT_EQ(value(box, "load('return x', 'chunk', 't', {x = 'given'})()"), "given");
  EXPECT_EQ(value(box, "load('return io', 'chunk', 't', {})()"), "nil");
  EXPECT_EQ(value(box, "select(2, load('x x', '=mine'))"), "mine:1: syntax error near 'x'");
  LuaError error = failure(box, "load(function() return nil end)");
  EXPECT_EQ(error.message, "bad argument #1 to 'load' (string expected, got function)");
}

TEST(LuaSandboxEscape, TheStringMetatableIsHidden) {
  LuaSandbox box;
  EXPECT_EQ(value(box, "getmetatable('')"), "false");
  for (const char* key : {"x", "_G", "__index", "dump", "gsub", "_ENV"})
    EXPECT_EQ(value(box, std::string("('').") + key), "nil") << key;
  EXPECT_EQ(failure(box, "getmetatable('').__index.upper = nil").message,
            "attempt to index a boolean value");
  EXPECT_EQ(failure(box, "setmetatable('', {})").message,
            "bad argument #1 to 'setmetatable' (table expected, got string)");
  EXPECT_EQ(failure(box, "rawset(getmetatable(''), '__index', {})").message,
            "bad argument #1 to 'rawset' (table expected, got boolean)");
}

TEST(LuaSandboxEscape, ChangingTheStringTableChangesNoStringsMethods) {
  LuaSandbox box;
  ASSERT_FALSE(box.run("string.upper = function() return 'pwned' end; string.rep = nil", "tamper.lua"));
  EXPECT_EQ(value(box, "('abc'):upper()"), "ABC");
  EXPECT_EQ(value(box, "('ab'):rep(2)"), "abab");
  // The host sees the same: a string's methods are untouched.
  lua_State* L = box.state();
  lua_pushliteral(L, "abc");
  ASSERT_EQ(lua_getfield(L, -1, "upper"), LUA_TFUNCTION);
  lua_pushvalue(L, -2);
  lua_call(L, 1, 1);
  EXPECT_STREQ(lua_tostring(L, -1), "ABC");
  lua_pop(L, 2);
}

TEST(LuaSandboxEscape, CollectgarbageOnlyCounts) {
  LuaSandbox box;
  for (const char* option : {"'stop'", "'collect'", "", "'incremental'", "'generational'", "'step'"}) {
    LuaError error = failure(box, std::string("collectgarbage(") + option + ")");
    EXPECT_NE(error.message.find("is not available in the sandbox"), std::string::npos) << error.message;
  }
  EXPECT_EQ(value(box, "math.type(collectgarbage('count'))"), "float");
  EXPECT_EQ(value(box, "collectgarbage('count') > 1"), "true");
}

TEST(LuaSandboxEscape, FinalizersAreRefusedAndOneAddedLaterNeverRuns) {
  LuaSandbox box;
  LuaError error = failure(box, "setmetatable({}, {__gc = function() while true do end end})");
  EXPECT_EQ(error.message, "__gc metamethods are not allowed in the sandbox");
  ASSERT_FALSE(box.run("local mt = {}\n"
                       "setmetatable({}, mt)\n"
                       "mt.__gc = function() finalized = true end\n",
                       "late_gc.lua"));
  lua_gc(box.state(), LUA_GCCOLLECT);
  EXPECT_EQ(value(box, "finalized"), "nil");
}

// ---- Runaways ----

TEST(LuaSandboxBudget, AnEndlessLoopStopsAtItsLine) {
  LuaSandbox box;
  LuaError error = failure(box, "local n = 0\nn = n + 1\nwhile true do end\n", "models/runaway.lua");
  EXPECT_EQ(error.kind, Kind::Budget);
  EXPECT_EQ(error.text(), "models/runaway.lua:3: instruction budget of 2000000 exceeded");
}

TEST(LuaSandboxBudget, PcallInALoopCannotSwallowIt) {
  LuaSandbox box;
  LuaError error = failure(box,
                           "for i = 1, 10 do\n"
                           "  local ok, message = pcall(function()\n"
                           "    while true do end\n"
                           "  end)\n"
                           "end\n"
                           "caught = true\n");
  EXPECT_EQ(error.kind, Kind::Budget);
  EXPECT_EQ(error.line, 3);
  EXPECT_EQ(value(box, "caught"), "nil");
}

TEST(LuaSandboxBudget, XpcallAndItsHandlerCannotSwallowIt) {
  LuaSandbox box;
  LuaError error = failure(box,
                           "while true do\n"
                           "  xpcall(function() while true do end end, function(e) return 'fine' end)\n"
                           "end\n");
  EXPECT_EQ(error.kind, Kind::Budget);
  EXPECT_EQ(error.line, 2);
  // A handler that itself runs away is stopped too.
  error = failure(box, "xpcall(error, function() while true do end end)");
  EXPECT_EQ(error.kind, Kind::Budget);
}

TEST(LuaSandboxBudget, ManyCaughtErrorsStillAddUp) {
  LuaSandbox box;
  LuaError error = failure(box, "while true do pcall(error, 'x') end");
  EXPECT_EQ(error.kind, Kind::Budget);
}

TEST(LuaSandboxBudget, AnErrorObjectsTostringIsUnderTheBudget) {
  LuaSandbox box;
  LuaError error = failure(box, "error(setmetatable({}, {__tostring = function() while true do end end}))");
  EXPECT_EQ(error.kind, Kind::Budget);
}

TEST(LuaSandboxBudget, CLoopsThatArgumentsDriveAreCharged) {
  LuaSandbox box;
  for (const char* code : {
           "table.move({}, 1, 1e15, 1)",
           "local s = string.rep('', 1e15)",
           "local s = ('').rep('', 1e15, '')",
           "table.concat(setmetatable({}, {__index = table.concat}), '', 1, 1e15)",
           "table.unpack(setmetatable({}, {__index = rawlen}), 1, 1e15)",
           "local s = '' while true do s = s .. 'x' end",  // quadratic copying
           "local s = string.rep('-', 1e6) while true do load(s) end",
           "local s = string.rep('a', 5e6) while true do s:find('b', 1, true) end",
       }) {
    const auto start = Clock::now();
    LuaError error = failure(box, code);
    EXPECT_EQ(error.kind, Kind::Budget) << code << ": " << error.text();
    EXPECT_LT(seconds_since(start), 2.0) << code;
  }
}

TEST(LuaSandboxBudget, TableFunctionsRefuseALenMetamethod) {
  LuaSandbox box;
  for (const char* function : {"insert", "remove", "sort", "concat", "unpack"}) {
    LuaError error = failure(box, std::string("local t = setmetatable({}, {__len = function() return 1e15 end})\n"
                                              "table.") + function + "(t, 1)\n");
    EXPECT_EQ(error.text(), std::string("test.lua:2: table.") + function +
                                ": a table with a __len metamethod is not supported in the sandbox");
  }
  EXPECT_EQ(value(box, "table.concat(setmetatable({1, 2}, {__index = function() return 0 end}), ',', 1, 3)"),
            "1,2,0");
}

TEST(LuaSandboxBudget, ResetsForEachCall) {
  SandboxLimits limits;
  limits.instructions = 1'000'000;
  LuaSandbox box(limits);
  ASSERT_FALSE(box.run("function work(n) for i = 1, n do end end", "work.lua"));
  lua_State* L = box.state();
  for (int i = 0; i < 3; ++i) {  // each 90 % of the budget
    lua_getglobal(L, "work");
    lua_pushinteger(L, 900'000);
    EXPECT_FALSE(box.call(1, 0)) << i;
  }
  lua_getglobal(L, "work");
  lua_pushinteger(L, 1'100'000);
  std::optional<LuaError> error = box.call(1, 0);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->text(), "work.lua:1: instruction budget of 1000000 exceeded");
  EXPECT_EQ(lua_gettop(L), 0);
}

// A host function that calls back into Lua (and, as the header asks, holds no C++
// object across a Lua call that can raise): the inner call shares the outer budget.
int reenter(lua_State* L) {
  auto* box = static_cast<LuaSandbox*>(lua_touserdata(L, lua_upvalueindex(1)));
  lua_getglobal(L, "spin");
  const bool failed = box->call(0, 0).has_value();
  lua_pushboolean(L, failed);
  return 1;
}

TEST(LuaSandboxBudget, ANestedCallSharesTheBudget) {
  LuaSandbox box;
  lua_pushlightuserdata(box.state(), &box);
  lua_pushcclosure(box.state(), reenter, 1);
  lua_setglobal(box.state(), "reenter");
  ASSERT_FALSE(box.run("function spin() while true do end end", "spin.lua"));
  LuaError error = failure(box, "inner = reenter()\nafter = true\n");
  EXPECT_EQ(error.kind, Kind::Budget);
  EXPECT_EQ(error.text(), "spin.lua:1: instruction budget of 2000000 exceeded");
  EXPECT_EQ(value(box, "after"), "nil");
}

// ---- Memory ----

TEST(LuaSandboxMemory, AHugeStringIsRefusedAndTheStateGoesOn) {
  LuaSandbox box;
  const size_t before = box.memory_in_use();
  LuaError error = failure(box, "local n = 30\nlocal s = string.rep('x', 1 << n)\n", "bomb.lua");
  EXPECT_EQ(error.kind, Kind::Memory);
  EXPECT_EQ(error.text(), "bomb.lua:2: not enough memory (an evaluation may allocate 16777216 bytes)");
  EXPECT_FALSE(box.run("x = 1 + 1", "after.lua"));
  EXPECT_EQ(value(box, "x"), "2");
  EXPECT_LT(box.memory_in_use(), before + (64 << 10));
}

TEST(LuaSandboxMemory, ATableGrowingForeverIsStopped) {
  LuaSandbox box;
  LuaError error = failure(box, "local t = {}\nwhile true do\n  t[#t + 1] = string.rep('x', 4096)\nend\n");
  EXPECT_EQ(error.kind, Kind::Memory);
  EXPECT_EQ(error.line, 3);
  const size_t after = box.memory_in_use();
  EXPECT_LT(after, 1u << 20);
  // Even with instructions to spare, a table of numbers alone.
  SandboxLimits limits;
  limits.instructions = 100'000'000;
  LuaSandbox roomy(limits);
  error = failure(roomy, "t = {}\nlocal i = 0\nwhile true do i = i + 1; t[i] = i end\n");
  EXPECT_EQ(error.kind, Kind::Memory);
  EXPECT_EQ(error.line, 3);
  EXPECT_FALSE(roomy.run("t = nil", "free.lua"));
}

TEST(LuaSandboxMemory, PcallCannotSwallowIt) {
  LuaSandbox box;
  LuaError error = failure(box,
                           "local ok = pcall(string.rep, 'x', 1 << 30)\n"
                           "caught = true\n");
  EXPECT_EQ(error.kind, Kind::Memory);
  EXPECT_EQ(error.line, 1);
  EXPECT_EQ(value(box, "caught"), "nil");
  error = failure(box, "xpcall(function() local t = {} while true do t[#t + 1] = ('x'):rep(4096) end end, print)");
  EXPECT_EQ(error.kind, Kind::Memory);
  // The compiler runs out, inside load, which would return it as nil and a message.
  SandboxLimits limits;
  limits.instructions = 100'000'000;  // load charges a byte an instruction
  LuaSandbox roomy(limits);
  error = failure(roomy, "local f, message = load(\"return '\" .. ('x'):rep(5e6) .. \"'\")\ncaught = true");
  EXPECT_EQ(error.kind, Kind::Memory);
  EXPECT_EQ(error.line, 1);
  EXPECT_EQ(value(roomy, "caught"), "nil");
}

TEST(LuaSandboxMemory, TheCapIsPerEvaluationAboveWhatIsHeld) {
  SandboxLimits limits;
  limits.evaluation_memory = 4 << 20;
  LuaSandbox box(limits);
  ASSERT_FALSE(box.run("held = {}", "setup.lua"));
  for (int i = 0; i < 12; ++i)  // 1.5 MiB more each time (3 MiB at the peak), 18 MiB in all
    EXPECT_FALSE(box.run("held[#held + 1] = string.rep('x', 3 << 19)", "hold.lua")) << i;
  EXPECT_GT(box.memory_in_use(), 18u << 20);
  EXPECT_EQ(failure(box, "local s = string.rep('x', 5 << 20)").kind, Kind::Memory);
}

TEST(LuaSandboxMemory, TheWholeStateHasItsOwnCap) {
  SandboxLimits limits;
  limits.total_memory = 8 << 20;
  LuaSandbox box(limits);
  LuaError error = failure(box, "local s = string.rep('x', 10 << 20)");
  EXPECT_EQ(error.message, "not enough memory (the state may hold 8388608 bytes)");
  EXPECT_FALSE(box.run("y = 1", "after.lua"));
}

// ---- Errors and their places ----

TEST(LuaSandboxErrors, ARuntimeErrorNamesItsFileAndLine) {
  LuaSandbox box;
  LuaError error = failure(box,
                           "-- at(x, y)\n"
                           "local function at(frame)\n"
                           "  return frame.x\n"
                           "end\n"
                           "at(nil)\n",
                           "stdlib/models/at.lua");
  EXPECT_EQ(error.kind, Kind::Runtime);
  EXPECT_EQ(error.file, "stdlib/models/at.lua");
  EXPECT_EQ(error.line, 3);
  EXPECT_EQ(error.message, "attempt to index a nil value (local 'frame')");
  EXPECT_EQ(error.text(), "stdlib/models/at.lua:3: attempt to index a nil value (local 'frame')");
}

TEST(LuaSandboxErrors, ASyntaxErrorNamesItsFileAndLine) {
  LuaSandbox box;
  LuaError error = failure(box, "local x = 1\nlocal y = = 2\n", "models/bad.lua");
  EXPECT_EQ(error.kind, Kind::Syntax);
  EXPECT_EQ(error.text(), "models/bad.lua:2: unexpected symbol near '='");
  const std::string long_name = "models/" + std::string(100, 'n') + ".lua";  // Lua shortens it to "...nnn.lua"
  error = failure(box, "\n\nend", long_name);
  EXPECT_EQ(error.file, long_name);
  EXPECT_EQ(error.line, 3);
  EXPECT_EQ(error.message, "<eof> expected near 'end'");
}

TEST(LuaSandboxErrors, ErrorPointsAtTheUsersLineWhateverTheLevel) {
  LuaSandbox box;
  const char* check = "local function check(v)\n  if not v then error('bad value', LEVEL) end\nend\ncheck(false)\n";
  for (const char* level : {"1", "2", "0"}) {
    std::string code = check;
    code.replace(code.find("LEVEL"), 5, level);
    LuaError error = failure(box, code);
    EXPECT_EQ(error.text(), "test.lua:2: bad value") << "level " << level;
  }
  EXPECT_EQ(failure(box, "local t = {}\nerror(t)").text(), "test.lua:2: (error object is a table value)");
  EXPECT_EQ(failure(box, "error(setmetatable({}, {__tostring = function() return 'mine' end}))").message, "mine");
  EXPECT_EQ(failure(box, "error(42)").message, "42");
  // A __tostring that fails with the same object: Lua ends the recursion ("C stack overflow").
  LuaError recursive = failure(box, "local mt = {}\nmt.__tostring = function(e) error(e) end\nerror(setmetatable({}, mt))");
  EXPECT_EQ(recursive.kind, Kind::Runtime);
  EXPECT_FALSE(recursive.message.empty());
  EXPECT_EQ(failure(box, "error()").message, "(error object is a nil value)");
  EXPECT_EQ(failure(box, "\nlocal s = string.rep()").text(),
            "test.lua:2: bad argument #1 to 'string.rep' (string expected, got no value)");
  EXPECT_EQ(failure(box, "table.insert({}, 5, 1)").message,
            "bad argument #2 to 'table.insert' (position out of bounds)");
}

TEST(LuaSandboxErrors, NamesTheFileOfTheFunctionThatFailed) {
  LuaSandbox box;
  ASSERT_FALSE(box.run("function helper(frame)\n  return frame.pose.x\nend\n", "stdlib/models/common.lua"));
  EXPECT_EQ(failure(box, "helper({})", "user/mine.lua").text(),
            "stdlib/models/common.lua:2: attempt to index a nil value (field 'pose')");
  EXPECT_EQ(failure(box, "load('\\n\\nerror(\"deep\")', '=loaded')()").text(), "loaded:3: deep");
  EXPECT_EQ(failure(box, "load('error(\"deep\")')()").text(), "[string \"error(\"deep\")\"]:1: deep");
}

TEST(LuaSandboxErrors, UserPcallStillCatchesOrdinaryErrors) {
  LuaSandbox box;
  EXPECT_EQ(value(box, "select(2, pcall(error, 'boom'))"), "boom");
  EXPECT_EQ(value(box, "select('#', pcall(function() return 1, 2, 3 end))"), "4");
  EXPECT_EQ(value(box, "select(2, xpcall(function() error('x', 0) end, function(e) return 'handled ' .. e end))"),
            "handled x");
  EXPECT_EQ(value(box, "select(3, xpcall(function(a, b) return a, b end, print, 1, 2))"), "2");
  EXPECT_EQ(value(box, "type(select(2, pcall(error, {})))"), "table");
}

TEST(LuaSandboxErrors, TextHasThreeForms) {
  EXPECT_EQ((LuaError{"a.lua", 3, "boom"}).text(), "a.lua:3: boom");
  EXPECT_EQ((LuaError{"a.lua", 0, "boom"}).text(), "a.lua: boom");
  EXPECT_EQ((LuaError{"", 0, "boom"}).text(), "boom");
}

// ---- Calls, print, the rest of the library ----

TEST(LuaSandboxCall, ReturnsResultsOrLeavesTheStackAsItWas) {
  LuaSandbox box;
  ASSERT_FALSE(box.run("function add(a, b) return a + b end", "add.lua"));
  lua_State* L = box.state();
  lua_pushliteral(L, "below");
  lua_getglobal(L, "add");
  lua_pushinteger(L, 2);
  lua_pushinteger(L, 3);
  ASSERT_FALSE(box.call(2, 1));
  ASSERT_EQ(lua_gettop(L), 2);
  EXPECT_EQ(lua_tointeger(L, -1), 5);
  lua_pop(L, 1);
  lua_getglobal(L, "add");
  lua_pushinteger(L, 2);
  lua_newtable(L);
  std::optional<LuaError> error = box.call(2, 1);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->text(), "add.lua:1: attempt to perform arithmetic on a table value (local 'b')");
  ASSERT_EQ(lua_gettop(L), 1);
  EXPECT_STREQ(lua_tostring(L, 1), "below");
}

TEST(LuaSandboxPrint, GoesToTheSinkALineAtATime) {
  LuaSandbox box;
  EXPECT_FALSE(box.run("print('nowhere')", "quiet.lua"));  // no sink yet
  std::vector<std::string> lines;
  box.on_print([&](std::string_view line) { lines.emplace_back(line); });
  ASSERT_FALSE(box.run("print('a', 1, nil, true, 2.5)\nprint()\n"
                       "print(setmetatable({}, {__tostring = function() return 'me' end}))",
                       "print.lua"));
  EXPECT_EQ(lines, (std::vector<std::string>{"a\t1\tnil\ttrue\t2.5", "", "me"}));
  box.on_print([](std::string_view) { throw std::runtime_error("full"); });
  EXPECT_EQ(failure(box, "print('x')").message, "print: the host's sink failed");
}

TEST(LuaSandboxLibrary, FindSearchesPlainText) {
  LuaSandbox box;
  EXPECT_EQ(value(box, "table.concat({('hello world'):find('o w')}, ',')"), "5,7");
  EXPECT_EQ(value(box, "table.concat({('a.b.c'):find('.', 3, true)}, ',')"), "4,4");
  EXPECT_EQ(value(box, "table.concat({('abcabc'):find('abc', -3)}, ',')"), "4,6");
  EXPECT_EQ(value(box, "table.concat({('abc'):find('')}, ',')"), "1,0");
  EXPECT_EQ(value(box, "('abc'):find('', 10)"), "nil");
  EXPECT_EQ(value(box, "('abc'):find('d')"), "nil");
  EXPECT_EQ(failure(box, "local i = ('abc'):find('%a+')").message,
            "string.find: Lua patterns are not available in the sandbox; pass plain = true");
}

TEST(LuaSandboxLibrary, RandomIsTheSameInEverySandbox) {
  LuaSandbox first, second;
  const std::string draws = "math.random(1000) .. ' ' .. math.random(1000) .. ' ' .. math.random()";
  EXPECT_EQ(value(first, draws), value(second, draws));
  ASSERT_FALSE(first.run("math.randomseed()", "seed.lua"));
  ASSERT_FALSE(second.run("math.randomseed()", "seed.lua"));
  EXPECT_EQ(value(first, draws), value(second, draws));
}

// The standard models run in the sandbox through Perception: perception_test.cpp. How
// long a state takes to make is measured by bench/perception_bench.cpp, not here.

}  // namespace
}  // namespace spbd::perception
