// The Lua module: `local spbd = require "spbd"`, then spbd.open{world = ...} gives a
// session (spbd/session/session.h) with a method for each of its calls. Like the REPL,
// it holds no logic: every method is one session call, its Reply returned as
// `ok, text` (and a third value when the on_event function failed meanwhile). Errors in
// the arguments (a missing world, a number where a name goes) are Lua errors naming the
// argument, as Lua's own functions raise them.
//
// Lua raises errors with longjmp, which would skip C++ destructors: every check that
// may raise comes before a C++ object is made in its frame (arguments are checked in a
// pass of their own, then read), and trace events reach Lua inside a protected call.
#include <lua.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/session/session.h"

namespace {

using spbd::session::Reply;
using spbd::session::Session;

constexpr const char* kSessionType = "spbd.session";

struct Handle {
  std::unique_ptr<Session> session;
  int on_event = LUA_NOREF;    // the Lua function trace events go to
  lua_State* L = nullptr;      // the thread of the call under way
  std::string callback_error;  // what the on_event function raised, for the next reply
};

Handle& handle(lua_State* L) { return *static_cast<Handle*>(luaL_checkudata(L, 1, kSessionType)); }

// The session of `self`, its calls' thread noted for trace events.
Session& session(lua_State* L) {
  Handle& h = handle(L);
  if (!h.session) luaL_error(L, "the session is closed");
  h.L = L;
  return *h.session;
}

int reply(lua_State* L, const Reply& r) {
  lua_pushboolean(L, r.ok);
  lua_pushlstring(L, r.text.data(), r.text.size());
  Handle& h = *static_cast<Handle*>(lua_touserdata(L, 1));
  if (h.callback_error.empty()) return 2;
  lua_pushstring(L, h.callback_error.c_str());
  h.callback_error.clear();
  return 3;
}

std::string string_at(lua_State* L, int index) {
  size_t n = 0;
  const char* s = luaL_checklstring(L, index, &n);
  return std::string(s, n);
}

std::string optional_string(lua_State* L, int index) {
  return lua_isnoneornil(L, index) ? "" : string_at(L, index);
}

// Raises unless `index` holds nothing or a list of strings ({"choose", "hop", "1"}).
void check_strings(lua_State* L, int index) {
  if (lua_isnoneornil(L, index)) return;
  luaL_checktype(L, index, LUA_TTABLE);
  for (lua_Integer i = 1; lua_geti(L, index, i) != LUA_TNIL; ++i) {
    if (lua_type(L, -1) != LUA_TSTRING) luaL_argerror(L, index, "a list of strings is wanted");
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

// The strings of a list that check_strings accepted.
std::vector<std::string> strings_at(lua_State* L, int index) {
  std::vector<std::string> out;
  if (lua_isnoneornil(L, index)) return out;
  for (lua_Integer i = 1; lua_geti(L, index, i) != LUA_TNIL; ++i) {
    size_t n = 0;
    const char* s = lua_tolstring(L, -1, &n);
    out.emplace_back(s, n);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

// Raises unless `index` holds nothing or a task's arguments: {side = 1.5, what = "front"}.
void check_arguments(lua_State* L, int index) {
  if (lua_isnoneornil(L, index)) return;
  luaL_checktype(L, index, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, index)) {
    int value = lua_type(L, -1);
    if (lua_type(L, -2) != LUA_TSTRING || (value != LUA_TNUMBER && value != LUA_TSTRING))
      luaL_argerror(L, index, "arguments are name = number or name = \"word\"");
    lua_pop(L, 1);
  }
}

// The arguments check_arguments accepted, as "name=value" (the text's units).
std::vector<std::string> arguments_at(lua_State* L, int index) {
  std::vector<std::string> out;
  if (lua_isnoneornil(L, index)) return out;
  lua_pushnil(L);
  while (lua_next(L, index)) {
    lua_pushvalue(L, -1);  // lua_tolstring turns a number into a string in place: a copy
    out.push_back(std::string(lua_tostring(L, -3)) + "=" + lua_tostring(L, -1));
    lua_pop(L, 2);
  }
  return out;
}

// --- spbd.open ---------------------------------------------------------------------------

// spbd.open{world = "hall.world", seed = 1, models = {"mine.lua"}, max_time = 600,
// start = {x, y, degrees}, robot = "sim" | "ros" | "ros:NAMESPACE", ros_topics =
// "stage_ros" | "rosaria" | "p2os", map_topic = "/map"} -> session, or nil and the reason.
// The fields of spbd.open's table, pushed at 2 (world), 3 (seed), 4 (max_time),
// 5 (models), 6 (start), 7 (robot), 8 (ros_topics) and 9 (map_topic), each checked;
// raises on a wrong one.
void check_open(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  int world = lua_getfield(L, 1, "world");
  if (world != LUA_TSTRING && world != LUA_TNIL) luaL_argerror(L, 1, "world must be a file name");
  if (lua_getfield(L, 1, "seed") != LUA_TNIL && !lua_isinteger(L, 3)) luaL_argerror(L, 1, "seed must be a whole number");
  if (lua_getfield(L, 1, "max_time") != LUA_TNIL && !lua_isnumber(L, 4)) luaL_argerror(L, 1, "max_time must be seconds");
  lua_getfield(L, 1, "models");
  check_strings(L, 5);
  if (lua_getfield(L, 1, "start") != LUA_TNIL) {
    luaL_checktype(L, 6, LUA_TTABLE);
    for (int i = 1; i <= 3; ++i) {
      if (lua_geti(L, 6, i) != LUA_TNUMBER) luaL_argerror(L, 1, "start = {x, y, degrees}");
      lua_pop(L, 1);
    }
  }
  int robot = lua_getfield(L, 1, "robot");
  if (robot != LUA_TNIL && robot != LUA_TSTRING) luaL_argerror(L, 1, "robot = \"sim\", \"ros\" or \"ros:NAMESPACE\"");
  bool simulated = robot == LUA_TNIL || std::string_view(lua_tostring(L, 7)) == "sim";
  if (simulated && world == LUA_TNIL) luaL_argerror(L, 1, "world = \"FILE\" is needed to simulate a robot");
  int topics = lua_getfield(L, 1, "ros_topics");
  if (topics != LUA_TNIL && topics != LUA_TSTRING) luaL_argerror(L, 1, "ros_topics = \"stage_ros\", \"rosaria\" or \"p2os\"");
  int map_topic = lua_getfield(L, 1, "map_topic");
  if (map_topic != LUA_TNIL && map_topic != LUA_TSTRING) luaL_argerror(L, 1, "map_topic = \"/map\" (a ROS topic)");
  if (map_topic != LUA_TNIL && simulated) luaL_argerror(L, 1, "map_topic is for a ROS robot (robot = \"ros\")");
}

int open(lua_State* L) {
  check_open(L);
  spbd::session::Options o;
  if (!lua_isnil(L, 2)) o.world = lua_tostring(L, 2);
  if (!lua_isnil(L, 7)) {
    std::string error;
    auto choice = spbd::session::parse_robot_choice(lua_tostring(L, 7), error);
    if (!choice) return lua_pushnil(L), lua_pushstring(L, error.c_str()), 2;
    o.robot = *choice;
  }
  if (!lua_isnil(L, 8)) o.ros_topics = lua_tostring(L, 8);
  if (!lua_isnil(L, 9)) o.map_topic = lua_tostring(L, 9);
  if (!lua_isnil(L, 3)) o.seed = static_cast<uint64_t>(lua_tointeger(L, 3));
  if (!lua_isnil(L, 4)) o.max_time = lua_tonumber(L, 4);
  o.model_files = strings_at(L, 5);
  if (!lua_isnil(L, 6)) {
    double v[3];
    for (int i = 0; i < 3; ++i) v[i] = (lua_geti(L, 6, i + 1), lua_tonumber(L, -1));
    o.start = spbd::robot::Pose2D{v[0], v[1], v[2] * std::numbers::pi / 180};
  }
  Reply opened;
  std::unique_ptr<Session> s = Session::open(o, opened);
  if (!s) {
    lua_pushnil(L);
    lua_pushstring(L, opened.text.c_str());
    return 2;
  }
  auto* h = static_cast<Handle*>(lua_newuserdatauv(L, sizeof(Handle), 0));
  new (h) Handle{std::move(s), LUA_NOREF, L, {}};
  luaL_setmetatable(L, kSessionType);
  return 1;
}

// --- the session's methods -----------------------------------------------------------------

int load(lua_State* L) { return reply(L, session(L).load(string_at(L, 2))); }
int save(lua_State* L) { return reply(L, session(L).save(optional_string(L, 2))); }
int check(lua_State* L) { return reply(L, session(L).check()); }
int formatted(lua_State* L) { return reply(L, session(L).formatted()); }
int define(lua_State* L) { return reply(L, session(L).define(string_at(L, 2), {"lua", 1, 1, ""})); }
int edit(lua_State* L) {
  Session& s = session(L);
  check_strings(L, 2);
  return reply(L, s.edit(strings_at(L, 2)));
}
int undo(lua_State* L) { return reply(L, session(L).undo()); }
int stop(lua_State* L) { return reply(L, session(L).stop()); }
int query(lua_State* L) { return reply(L, session(L).query(string_at(L, 2), {"lua", 1, 1, ""})); }
int facts(lua_State* L) { return reply(L, session(L).facts()); }
int show(lua_State* L) { return reply(L, session(L).show()); }
int render(lua_State* L) { return reply(L, session(L).render(string_at(L, 2))); }
int demo_start(lua_State* L) { return reply(L, session(L).demo_start(optional_string(L, 2))); }
int demo_stop(lua_State* L) { return reply(L, session(L).demo_stop()); }
int demo_compile(lua_State* L) { return reply(L, session(L).demo_compile(optional_string(L, 2))); }
int restore(lua_State* L) {
  Session& s = session(L);
  luaL_checkstring(L, 2);
  lua_Integer k = luaL_checkinteger(L, 3);
  if (k < 1) luaL_argerror(L, 3, "a transition is counted from 1");
  return reply(L, s.restore(lua_tostring(L, 2), static_cast<size_t>(k)));
}

int text(lua_State* L) {
  const std::string& t = session(L).text();
  lua_pushlstring(L, t.data(), t.size());
  return 1;
}

int tasks(lua_State* L) {
  std::vector<std::string> names = session(L).task_names();
  lua_createtable(L, static_cast<int>(names.size()), 0);
  for (size_t i = 0; i < names.size(); ++i) lua_pushstring(L, names[i].c_str()), lua_seti(L, -2, static_cast<lua_Integer>(i + 1));
  return 1;
}

int time(lua_State* L) { return lua_pushnumber(L, session(L).time()), 1; }

// x, y (metres) and the heading in degrees.
int pose(lua_State* L) {
  spbd::robot::Pose2D p = session(L).pose();
  lua_pushnumber(L, p.x);
  lua_pushnumber(L, p.y);
  lua_pushnumber(L, p.yaw * 180 / std::numbers::pi);
  return 3;
}

// How far advance() goes: nothing (to the end), {ticks = N}, {seconds = S}, {transition = true}.
spbd::session::Advance how_far(lua_State* L, int index) {
  using Until = spbd::session::Advance::Until;
  if (lua_isnoneornil(L, index)) return {};
  luaL_checktype(L, index, LUA_TTABLE);
  if (lua_getfield(L, index, "ticks") != LUA_TNIL) return {Until::Ticks, static_cast<double>(luaL_checkinteger(L, -1))};
  if (lua_getfield(L, index, "seconds") != LUA_TNIL) return {Until::Seconds, luaL_checknumber(L, -1)};
  if (lua_getfield(L, index, "transition") != LUA_TNIL) return {Until::Transition, 0};
  luaL_argerror(L, index, "give ticks = N, seconds = S or transition = true");
  return {};
}

int advance(lua_State* L) { return reply(L, session(L).advance(how_far(L, 2))); }

// s:run("square", {side = 1.5}, {seconds = 10}): begin, then advance.
int run(lua_State* L) {
  Session& s = session(L);
  luaL_checkstring(L, 2);
  check_arguments(L, 3);
  spbd::session::Advance how = how_far(L, 4);
  Reply begun = s.begin(lua_tostring(L, 2), arguments_at(L, 3));
  if (!begun.ok || !s.running()) return reply(L, begun);
  return reply(L, s.advance(how));
}

// s:drive("goto", 2, 1), s:drive("move_by", 0.5), s:drive("turn_by", 90): metres, degrees.
int drive(lua_State* L) {
  Session& s = session(L);
  luaL_checkstring(L, 2);
  for (int i = 3; i <= lua_gettop(L); ++i) luaL_checknumber(L, i);
  std::vector<double> values;
  for (int i = 3; i <= lua_gettop(L); ++i) values.push_back(lua_tonumber(L, i));
  return reply(L, s.drive(lua_tostring(L, 2), values));
}

// session:place(x, y[, degrees]): the simulated robot put there (as it faces, without a
// heading); session:reset(): back where its world starts it.
int place(lua_State* L) {
  Session& s = session(L);
  double x = luaL_checknumber(L, 2), y = luaL_checknumber(L, 3);
  double yaw = lua_isnoneornil(L, 4) ? s.pose().yaw : luaL_checknumber(L, 4) * std::numbers::pi / 180;
  return reply(L, s.place({x, y, yaw}));
}
// reset(): the world as its file starts it; reset(task): the robot where that task's
// demonstration began.
int reset(lua_State* L) {
  Session& s = session(L);
  return reply(L, lua_isnoneornil(L, 2) ? s.reset_world() : s.put_at_demonstration_start(string_at(L, 2)));
}

// In a protected call: the event (a light userdata at 1) as a table, to the function at 2.
int deliver(lua_State* S) {
  const auto& e = *static_cast<const spbd::runtime::TraceEvent*>(lua_touserdata(S, 1));
  lua_createtable(S, 0, 8);
  lua_pushnumber(S, e.time), lua_setfield(S, -2, "time");
  lua_pushstring(S, std::string(spbd::runtime::kind_name(e.kind)).c_str()), lua_setfield(S, -2, "kind");
  lua_pushstring(S, e.task.c_str()), lua_setfield(S, -2, "task");
  lua_pushstring(S, e.where.c_str()), lua_setfield(S, -2, "where");
  lua_pushstring(S, e.text.c_str()), lua_setfield(S, -2, "text");
  lua_pushnumber(S, e.pose.x), lua_setfield(S, -2, "x");
  lua_pushnumber(S, e.pose.y), lua_setfield(S, -2, "y");
  lua_pushnumber(S, e.pose.yaw * 180 / std::numbers::pi), lua_setfield(S, -2, "heading");
  lua_call(S, 1, 0);
  return 0;
}

// s:on_event(function(e) ... end): each trace event as {time, kind, task, where, text,
// x, y, heading}; nil stops them. An error in the function ends nothing: the first is
// the third value the call under way returns.
int on_event(lua_State* L) {
  Handle& h = handle(L);
  session(L);
  luaL_unref(L, LUA_REGISTRYINDEX, h.on_event);
  h.on_event = LUA_NOREF;
  if (lua_isnoneornil(L, 2)) return h.session->on_event({}), 0;
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  h.on_event = luaL_ref(L, LUA_REGISTRYINDEX);
  Handle* hp = &h;
  h.session->on_event([hp](const spbd::runtime::TraceEvent& e) {
    lua_State* S = hp->L;
    if (!lua_checkstack(S, 4)) return;
    lua_pushcfunction(S, deliver);
    lua_pushlightuserdata(S, const_cast<spbd::runtime::TraceEvent*>(&e));
    lua_rawgeti(S, LUA_REGISTRYINDEX, hp->on_event);
    if (lua_pcall(S, 2, 0, 0) == LUA_OK) return;
    if (hp->callback_error.empty()) hp->callback_error = lua_tostring(S, -1) ? lua_tostring(S, -1) : "an error in on_event";
    lua_pop(S, 1);
  });
  return 0;
}

// Closing (or collecting) a session stops the robot and ends a demonstration's recording.
int close(lua_State* L) {
  Handle& h = handle(L);
  if (h.session) {
    h.session->stop();
    if (h.session->demonstrating()) h.session->demo_stop();
  }
  h.session.reset();
  luaL_unref(L, LUA_REGISTRYINDEX, h.on_event);
  h.on_event = LUA_NOREF;
  return 0;
}

int collect(lua_State* L) {
  close(L);
  handle(L).~Handle();
  return 0;
}

constexpr luaL_Reg kMethods[] = {
    {"load", load}, {"save", save}, {"check", check}, {"formatted", formatted}, {"define", define},
    {"edit", edit}, {"undo", undo}, {"text", text}, {"tasks", tasks}, {"run", run}, {"advance", advance},
    {"stop", stop}, {"drive", drive}, {"place", place}, {"reset", reset}, {"query", query}, {"facts", facts}, {"show", show}, {"render", render},
    {"time", time}, {"pose", pose}, {"on_event", on_event}, {"demo_start", demo_start}, {"demo_stop", demo_stop},
    {"demo_compile", demo_compile}, {"restore", restore}, {"close", close}, {nullptr, nullptr}};

}  // namespace

extern "C" int luaopen_spbd(lua_State* L) {
  if (luaL_newmetatable(L, kSessionType)) {
    luaL_newlib(L, kMethods);
    lua_setfield(L, -2, "__index");
    lua_pushcfunction(L, collect);
    lua_setfield(L, -2, "__gc");
    lua_pushcfunction(L, close);
    lua_setfield(L, -2, "__close");
  }
  lua_pop(L, 1);
  lua_createtable(L, 0, 2);
  lua_pushcfunction(L, open);
  lua_setfield(L, -2, "open");
  lua_pushstring(L, "0.1.0");
  lua_setfield(L, -2, "version");
  return 1;
}
