// Lua raises errors with longjmp, which skips C++ destructors: in every function below
// that Lua calls, no object with a destructor is alive across a Lua call that may raise.
// Messages are built into a Job (which lives outside the protected call) and raised
// from there. Results are read with raw accesses, so no user metamethod runs.
#include "perception/lua_bridge.h"

#include <cctype>

#include <lua.hpp>

namespace spbd::perception {

namespace {

char kModelsKey;   // registry[&kModelsKey]: name -> { test, observe, draw, describe, params }
char kFrameKey;    // registry[&kFrameKey]: the frame table of the latest look()
char kContextKey;  // registry[&kContextKey]: its context table

constexpr const char* kAchievable[] = {"goto", "turn_to", "move_by", "turn_by"};
constexpr const char* kFields[] = {"signature", "achieve", "params", "test", "observe", "draw", "describe"};

// What a protected call works on: inputs, outputs, and the message of an error.
struct Job {
  Perception::Impl* impl = nullptr;
  const Atom* atom = nullptr;
  const Signature* sig = nullptr;
  const ModelInfo* info = nullptr;
  const robot::SensorFrame* frame = nullptr;
  const Context* context = nullptr;
  const std::array<double, 4>* reach = nullptr;
  bool holds = false;
  std::vector<std::vector<Arg>>* tuples = nullptr;
  std::vector<Shape>* shapes = nullptr;
  std::string* sentence = nullptr;
  std::string param;
  double value = 0;
  std::string message;
};

int raise(lua_State* L, Job& job) {
  lua_pushstring(L, job.message.c_str());
  return lua_error(L);
}

Job& job_of(lua_State* L) { return *static_cast<Job*>(lua_touserdata(L, 1)); }

// Runs fn(L) with the job as its only argument, inside the sandbox; errors without a
// place in Lua code are placed at the model's declaration.
std::optional<LuaError> protected_call(LuaSandbox& lua, lua_CFunction fn, Job& job) {
  lua_State* L = lua.state();
  lua_pushcfunction(L, fn);
  lua_pushlightuserdata(L, &job);
  auto error = lua.call(1, 0);
  if (error && error->file.empty() && job.info) {
    error->file = job.info->file;
    error->line = job.info->line;
  }
  return error;
}

void set_number(lua_State* L, const char* key, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, key);
}

void push_pose(lua_State* L, const robot::Pose2D& pose) {
  lua_createtable(L, 0, 3);
  set_number(L, "x", pose.x);
  set_number(L, "y", pose.y);
  set_number(L, "yaw", pose.yaw);
}

// --- declarations -------------------------------------------------------------------

bool is_name(const char* s) {
  if (!std::isalpha(static_cast<unsigned char>(*s))) return false;
  for (; *s; ++s)
    if (!std::isalnum(static_cast<unsigned char>(*s)) && *s != '_') return false;
  return true;
}

// Checks the declared table at index 1 of `model "name" { ... }`; fills the job's
// message and returns false if it is wrong.
bool check_fields(lua_State* L, Job& job, const char* name) {
  lua_pushnil(L);
  while (lua_next(L, 1)) {
    lua_pop(L, 1);
    bool known = false;
    if (lua_type(L, -1) == LUA_TSTRING)
      for (const char* f : kFields) known = known || std::string_view(lua_tostring(L, -1)) == f;
    if (!known) {
      job.message = std::string("the model of ") + name + " has an unknown field" +
                    (lua_type(L, -1) == LUA_TSTRING ? std::string(" '") + lua_tostring(L, -1) + "'" : "") +
                    "; its fields are signature, achieve, params, test, observe and draw";
      lua_pop(L, 1);
      return false;
    }
  }
  return true;
}

bool check_function(lua_State* L, Job& job, const char* name, const char* field, bool required) {
  int type = lua_getfield(L, 1, field);
  lua_pop(L, 1);
  if (type == LUA_TFUNCTION || (type == LUA_TNIL && !required)) return true;
  job.message = std::string("the model of ") + name + " needs `" + field + " = function(...) ... end`" +
                (type == LUA_TNIL ? "" : std::string(", not a ") + lua_typename(L, type));
  return false;
}

bool read_signature(lua_State* L, Job& job, Declaration& d, const char* name) {
  if (lua_getfield(L, 1, "signature") != LUA_TSTRING) {
    lua_pop(L, 1);
    job.message = std::string("the model of ") + name + " needs a signature, as in signature = \"" + name +
                  "(x: distance)\"";
    return false;
  }
  d.info.signature = lua_tostring(L, -1);
  lua_pop(L, 1);
  auto sig = parse_signature(d.info.signature, job.message);
  if (!sig) return false;
  if (sig->name != name) {
    job.message = std::string("the model of ") + name + " has the signature of '" + sig->name + "'";
    return false;
  }
  d.signature = std::move(*sig);
  return true;
}

bool read_achieve(lua_State* L, Job& job, Declaration& d, const char* name) {
  int type = lua_getfield(L, 1, "achieve");
  if (type == LUA_TNIL) return lua_pop(L, 1), true;
  std::string command = type == LUA_TSTRING ? lua_tostring(L, -1) : "";
  lua_pop(L, 1);
  for (const char* c : kAchievable)
    if (command == c) return d.info.achieve = command, true;
  job.message = std::string("the model of ") + name + ": achieve must be one of goto, turn_to, move_by, turn_by";
  return false;
}

// Copies the params table (names to numbers) into `d` and into a fresh table on the stack.
bool read_params(lua_State* L, Job& job, Declaration& d, const char* name) {
  lua_newtable(L);
  int type = lua_getfield(L, 1, "params");
  if (type == LUA_TNIL) return lua_pop(L, 1), true;
  if (type != LUA_TTABLE) {
    lua_pop(L, 1);
    job.message = std::string("the model of ") + name + ": params must be a table of names and numbers";
    return false;
  }
  lua_pushnil(L);
  while (lua_next(L, -2)) {
    if (lua_type(L, -2) != LUA_TSTRING || lua_type(L, -1) != LUA_TNUMBER) {
      lua_pop(L, 3);
      job.message = std::string("the model of ") + name + ": every parameter is a name with a number";
      return false;
    }
    d.info.params[lua_tostring(L, -2)] = lua_tonumber(L, -1);
    lua_pushvalue(L, -2);
    lua_insert(L, -2);
    lua_rawset(L, -5);
  }
  lua_pop(L, 1);
  return true;
}

// Stores { test, observe, draw, describe, params } (params on the stack's top) as models[name].
void store_model(lua_State* L, const char* name) {
  lua_createtable(L, 0, 5);
  lua_insert(L, -2);
  lua_setfield(L, -2, "params");
  for (const char* f : {"test", "observe", "draw", "describe"}) {
    lua_getfield(L, 1, f);
    lua_setfield(L, -2, f);
  }
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kModelsKey);
  lua_insert(L, -2);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

bool declare(lua_State* L, Job& job, const char* name, Declaration& d) {
  if (!check_fields(L, job, name) || !check_function(L, job, name, "test", true) ||
      !check_function(L, job, name, "observe", false) || !check_function(L, job, name, "draw", false) ||
      !check_function(L, job, name, "describe", false) ||
      !read_signature(L, job, d, name) || !read_achieve(L, job, d, name) || !read_params(L, job, d, name))
    return false;
  store_model(L, name);
  return true;
}

// The function `model "name"` returns: it takes the model's table.
int lua_declare(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_settop(L, 1);
  auto* impl = static_cast<Perception::Impl*>(lua_touserdata(L, lua_upvalueindex(1)));
  const char* name = lua_tostring(L, lua_upvalueindex(2));
  auto* pending = new Job;  // freed below on both paths; Lua errors only after delete
  auto* d = new Declaration;
  d->info.name = name;
  d->info.file = lua_tostring(L, lua_upvalueindex(3));
  d->info.line = static_cast<int>(lua_tointeger(L, lua_upvalueindex(4)));
  bool ok = declare(L, *pending, name, *d);
  if (ok) impl->declared(std::move(*d));
  delete d;
  if (ok) return delete pending, 0;
  lua_pushstring(L, pending->message.c_str());
  delete pending;
  return lua_error(L);
}

// model "name" -- remembers where it was called, for the model's file and line.
int lua_model(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  if (!is_name(name)) return luaL_error(L, "a model's name is a word of letters, digits and _, not '%s'", name);
  lua_Debug ar;
  bool placed = lua_getstack(L, 1, &ar) && lua_getinfo(L, "Sl", &ar);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushstring(L, name);
  lua_pushstring(L, placed && ar.source[0] == '@' ? ar.source + 1 : "");
  lua_pushinteger(L, placed ? ar.currentline : 0);
  lua_pushcclosure(L, lua_declare, 4);
  return 1;
}

// The message of a wrong tune(), or empty; sets nothing.
std::string check_tuning(lua_State* L, Perception::Impl* impl, const char* name, std::optional<size_t>& index) {
  index = impl->index_of(name);
  if (!index) return std::string("there is no model named '") + name + "' to tune";
  const ModelInfo& info = impl->infos()[*index];
  lua_pushnil(L);
  while (lua_next(L, 2)) {
    bool number = lua_type(L, -1) == LUA_TNUMBER;
    bool known = lua_type(L, -2) == LUA_TSTRING && info.params.count(lua_tostring(L, -2));
    if (!known || !number) {
      std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
      lua_pop(L, 2);
      if (!number && known) return "the parameter " + key + " of " + name + " takes a number";
      std::string names;
      for (const auto& [p, v] : info.params) names += (names.empty() ? "" : ", ") + p;
      return "the model of " + std::string(name) + " has no parameter '" + key + "'" +
             (names.empty() ? "" : " (its parameters: " + names + ")");
    }
    lua_pop(L, 1);
  }
  return {};
}

// tune("name", { param = number, ... })
int lua_tune(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  lua_settop(L, 2);
  auto* impl = static_cast<Perception::Impl*>(lua_touserdata(L, lua_upvalueindex(1)));
  std::optional<size_t> index;
  auto* message = new std::string(check_tuning(L, impl, name, index));
  if (!message->empty()) {
    lua_pushstring(L, message->c_str());
    delete message;
    return lua_error(L);
  }
  delete message;
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kModelsKey);
  lua_getfield(L, -1, name);
  lua_getfield(L, -1, "params");  // models[name].params, at index 5
  lua_pushnil(L);
  while (lua_next(L, 2)) {
    lua_pushvalue(L, -2);
    lua_pushvalue(L, -2);
    lua_rawset(L, 5);
    auto* param = new std::string(lua_tostring(L, -2));
    impl->tuned(*index, *param, lua_tonumber(L, -1));
    delete param;
    lua_pop(L, 1);
  }
  return 0;
}

int install(lua_State* L) {
  Job& job = job_of(L);
  lua_newtable(L);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kModelsKey);
  lua_pushlightuserdata(L, job.impl);
  lua_pushcclosure(L, lua_model, 1);
  lua_setglobal(L, "model");
  lua_pushlightuserdata(L, job.impl);
  lua_pushcclosure(L, lua_tune, 1);
  lua_setglobal(L, "tune");
  return 0;
}

// --- frames -------------------------------------------------------------------------

void push_scan(lua_State* L, const robot::RangeScan& scan) {
  lua_createtable(L, 0, 7);
  lua_pushstring(L, scan.sensor.c_str());
  lua_setfield(L, -2, "sensor");
  push_pose(L, scan.mount);
  lua_setfield(L, -2, "mount");
  set_number(L, "angle_min", scan.angle_min);
  set_number(L, "angle_increment", scan.angle_increment);
  set_number(L, "range_min", scan.range_min);
  set_number(L, "range_max", scan.range_max);
  lua_createtable(L, static_cast<int>(scan.ranges.size()), 0);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    lua_pushnumber(L, scan.ranges[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "ranges");
}

void push_frame(lua_State* L, const robot::SensorFrame& f) {
  lua_createtable(L, 0, 6);
  set_number(L, "time", f.time);
  push_pose(L, best_pose(f));
  lua_setfield(L, -2, "pose");
  push_pose(L, f.odometry);
  lua_setfield(L, -2, "odometry");
  lua_createtable(L, 0, 4);
  for (auto [key, pressed] : {std::pair{"front", f.bumpers.front}, {"back", f.bumpers.back},
                              {"left", f.bumpers.left}, {"right", f.bumpers.right}}) {
    lua_pushboolean(L, pressed);
    lua_setfield(L, -2, key);
  }
  lua_setfield(L, -2, "bumpers");
  lua_createtable(L, static_cast<int>(f.fiducials.size()), 0);
  for (size_t i = 0; i < f.fiducials.size(); ++i) {
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, f.fiducials[i].id);
    lua_setfield(L, -2, "id");
    set_number(L, "range", f.fiducials[i].range);
    set_number(L, "bearing", f.fiducials[i].bearing);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "fiducials");
  lua_createtable(L, static_cast<int>(f.scans.size()), 0);
  for (size_t i = 0; i < f.scans.size(); ++i) {
    push_scan(L, f.scans[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "scans");
}

// ctx.occupied(x, y): whether the map shows an obstacle at (x, y), world coordinates.
int lua_occupied(lua_State* L) {
  auto* map = static_cast<const world::OccupancyGrid*>(lua_touserdata(L, lua_upvalueindex(1)));
  lua_pushboolean(L, map->occupied_at(luaL_checknumber(L, 1), luaL_checknumber(L, 2)));
  return 1;
}

void push_context(lua_State* L, const Context& c, const std::array<double, 4>& reach) {
  lua_createtable(L, 0, 5);
  if (c.map) {
    lua_pushlightuserdata(L, const_cast<world::OccupancyGrid*>(c.map));
    lua_pushcclosure(L, lua_occupied, 1);
    lua_setfield(L, -2, "occupied");
  }
  push_pose(L, c.origin.start());
  lua_setfield(L, -2, "start");
  set_number(L, "turned", c.origin.turned());
  lua_createtable(L, 0, 2);
  set_number(L, "radius", c.robot ? c.robot->radius : 0);
  lua_createtable(L, 0, 4);
  const char* sides[] = {"front", "back", "left", "right"};  // the order of native_models.h's Side
  for (size_t s = 0; s < 4; ++s) set_number(L, sides[s], reach[s]);
  lua_setfield(L, -2, "reach");
  lua_setfield(L, -2, "robot");
  lua_createtable(L, static_cast<int>(c.objects.size()), 0);
  for (size_t i = 0; i < c.objects.size(); ++i) {
    const WorldObject& o = c.objects[i];
    lua_createtable(L, 0, 4);
    lua_pushstring(L, o.name.c_str());
    lua_setfield(L, -2, "name");
    lua_pushinteger(L, o.fiducial_id);
    lua_setfield(L, -2, "id");
    if (o.where) {
      set_number(L, "x", o.where->x);
      set_number(L, "y", o.where->y);
    }
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L, -2, "objects");
}

int build_frame(lua_State* L) {
  Job& job = job_of(L);
  push_frame(L, *job.frame);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kFrameKey);
  push_context(L, *job.context, *job.reach);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kContextKey);
  return 0;
}

// --- calls --------------------------------------------------------------------------

void push_arg(lua_State* L, const Arg& arg, Kind kind) {
  switch (arg.kind) {
    case Arg::Kind::Number:
      if (kind == Kind::Object) lua_pushinteger(L, static_cast<lua_Integer>(arg.number));
      else lua_pushnumber(L, arg.number);
      break;
    case Arg::Kind::Word: lua_pushstring(L, arg.word.c_str()); break;
    case Arg::Kind::Any: lua_pushliteral(L, "_"); break;
  }
}

// Pushes models[name][field]; false (nothing pushed) if the model has no such function.
bool push_model_function(lua_State* L, const std::string& name, const char* field) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kModelsKey);
  lua_getfield(L, -1, name.c_str());
  lua_getfield(L, -1, field);
  if (lua_type(L, -1) != LUA_TFUNCTION) return lua_pop(L, 3), false;
  lua_insert(L, -3);  // function, models, model
  lua_getfield(L, -1, "params");
  lua_insert(L, -4);  // params, function, models, model
  lua_pop(L, 2);      // params, function
  return true;
}

void push_args(lua_State* L, const Atom& atom, const Signature& sig) {
  lua_createtable(L, static_cast<int>(atom.args.size()), 0);
  for (size_t k = 0; k < atom.args.size(); ++k) {
    push_arg(L, atom.args[k], sig.kinds[k]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

// Calls fn(args..., frame, ctx, params) with `params` below `fn` on the stack:
// [params, fn, args?] -> [result]
void call_with_frame(lua_State* L, int nargs_before) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kFrameKey);
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kContextKey);
  lua_pushvalue(L, -4 - nargs_before);  // params
  lua_call(L, nargs_before + 3, 1);
  lua_remove(L, -2);  // the params copy below
}

int run_test(lua_State* L) {
  Job& job = job_of(L);
  if (!push_model_function(L, job.info->name, "test")) return 0;
  push_args(L, *job.atom, *job.sig);
  call_with_frame(L, 1);
  if (lua_type(L, -1) != LUA_TBOOLEAN) {
    job.message = std::string("test() gave ") + luaL_typename(L, -1) + ", not true or false";
    return raise(L, job);
  }
  job.holds = lua_toboolean(L, -1);
  return 0;
}

// Reads one observed tuple (the table on the stack's top) into the job; false if wrong.
bool read_tuple(lua_State* L, Job& job, size_t index) {
  size_t arity = job.sig->kinds.size();
  if (lua_type(L, -1) != LUA_TTABLE || lua_rawlen(L, -1) != arity) {
    job.message = "observe() gave, as atom " + std::to_string(index) + ", " +
                  (lua_type(L, -1) == LUA_TTABLE ? "a list of " + std::to_string(lua_rawlen(L, -1)) + " values"
                                                 : std::string("a ") + luaL_typename(L, -1)) +
                  "; each atom is a list of its " + std::to_string(arity) + " arguments";
    return false;
  }
  std::vector<Arg>& args = job.tuples->emplace_back();
  for (size_t k = 1; k <= arity; ++k) {
    int type = lua_rawgeti(L, -1, static_cast<lua_Integer>(k));
    if (type == LUA_TNUMBER) args.push_back(Arg::of(lua_tonumber(L, -1)));
    else if (type == LUA_TSTRING && std::string_view(lua_tostring(L, -1)) == "_") args.push_back(Arg::any());
    else if (type == LUA_TSTRING) args.push_back(Arg::of(std::string(lua_tostring(L, -1))));
    lua_pop(L, 1);
    if (type != LUA_TNUMBER && type != LUA_TSTRING) {
      job.message = "observe() gave a " + std::string(lua_typename(L, type)) + " as argument " + std::to_string(k) +
                    " of atom " + std::to_string(index) + "; arguments are numbers or words";
      return false;
    }
  }
  return true;
}

int run_observe(lua_State* L) {
  Job& job = job_of(L);
  if (!push_model_function(L, job.info->name, "observe")) return 0;
  call_with_frame(L, 0);
  if (lua_type(L, -1) != LUA_TTABLE) {
    job.message = std::string("observe() gave ") + luaL_typename(L, -1) + ", not a list of atoms";
    return raise(L, job);
  }
  size_t n = lua_rawlen(L, -1);
  for (size_t i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, static_cast<lua_Integer>(i));
    if (!read_tuple(L, job, i)) return raise(L, job);
    lua_pop(L, 1);
  }
  return 0;
}

double number_field(lua_State* L, const char* key) {
  lua_pushstring(L, key);
  lua_rawget(L, -2);
  double value = lua_type(L, -1) == LUA_TNUMBER ? lua_tonumber(L, -1) : 0;
  lua_pop(L, 1);
  return value;
}

// Reads one shape (the table on the stack's top); false if it is not one.
bool read_shape(lua_State* L, Job& job, size_t index) {
  const char* kinds[] = {"circle", "segment", "sector", "label"};
  std::optional<Shape::Kind> kind;
  if (lua_type(L, -1) == LUA_TTABLE) {
    lua_pushliteral(L, "kind");
    lua_rawget(L, -2);
    for (size_t k = 0; k < 4 && lua_type(L, -1) == LUA_TSTRING; ++k)
      if (std::string_view(lua_tostring(L, -1)) == kinds[k]) kind = static_cast<Shape::Kind>(k);
    lua_pop(L, 1);
  }
  if (!kind) {
    job.message = "draw() gave, as shape " + std::to_string(index) +
                  ", something that is not a shape: make them with circle(), segment(), sector() or label()";
    return false;
  }
  Shape& s = job.shapes->emplace_back();
  s.kind = *kind;
  s.x = number_field(L, "x"), s.y = number_field(L, "y"), s.x2 = number_field(L, "x2"), s.y2 = number_field(L, "y2");
  s.radius = number_field(L, "radius"), s.from = number_field(L, "from"), s.to = number_field(L, "to");
  lua_pushliteral(L, "text");
  if (lua_rawget(L, -2) == LUA_TSTRING) s.text = lua_tostring(L, -1);
  lua_pop(L, 1);
  return true;
}

int run_draw(lua_State* L) {
  Job& job = job_of(L);
  if (!push_model_function(L, job.info->name, "draw")) return 0;
  push_args(L, *job.atom, *job.sig);
  call_with_frame(L, 1);
  if (lua_type(L, -1) != LUA_TTABLE) {
    job.message = std::string("draw() gave ") + luaL_typename(L, -1) + ", not a list of shapes";
    return raise(L, job);
  }
  size_t n = lua_rawlen(L, -1);
  for (size_t i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, static_cast<lua_Integer>(i));
    if (!read_shape(L, job, i)) return raise(L, job);
    lua_pop(L, 1);
  }
  return 0;
}

// describe(args, params): the atom as a sentence for a person, with no frame (the page
// says it beside a step's atoms long after the robot was there).
int run_describe(lua_State* L) {
  Job& job = job_of(L);
  if (!push_model_function(L, job.info->name, "describe")) return 0;
  push_args(L, *job.atom, *job.sig);
  lua_pushvalue(L, -3);  // params
  lua_call(L, 2, 1);
  if (lua_type(L, -1) != LUA_TSTRING) {
    job.message = std::string("describe() gave ") + luaL_typename(L, -1) + ", not a string";
    return raise(L, job);
  }
  *job.sentence = lua_tostring(L, -1);
  return 0;
}

int set_param(lua_State* L) {
  Job& job = job_of(L);
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kModelsKey);
  lua_getfield(L, -1, job.info->name.c_str());
  lua_getfield(L, -1, "params");
  lua_pushnumber(L, job.value);
  lua_setfield(L, -2, job.param.c_str());
  return 0;
}

}  // namespace

std::optional<LuaError> install_declarations(LuaSandbox& lua, Perception::Impl* impl) {
  Job job;
  job.impl = impl;
  return protected_call(lua, install, job);
}

std::optional<LuaError> push_frame_tables(LuaSandbox& lua, const robot::SensorFrame& frame, const Context& context,
                                          const std::array<double, 4>& reach) {
  Job job;
  job.frame = &frame, job.context = &context, job.reach = &reach;
  return protected_call(lua, build_frame, job);
}

TestAnswer call_test(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info) {
  Job job;
  job.atom = &atom, job.sig = &sig, job.info = &info;
  auto error = protected_call(lua, run_test, job);
  return {job.holds && !error, error};
}

std::optional<LuaError> call_observe(LuaSandbox& lua, const Signature& sig, const ModelInfo& info,
                                     std::vector<std::vector<Arg>>& out) {
  Job job;
  job.sig = &sig, job.info = &info, job.tuples = &out;
  auto error = protected_call(lua, run_observe, job);
  if (error) out.clear();
  return error;
}

std::optional<LuaError> call_draw(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info,
                                  std::vector<Shape>& out) {
  Job job;
  job.atom = &atom, job.sig = &sig, job.info = &info, job.shapes = &out;
  auto error = protected_call(lua, run_draw, job);
  if (error) out.clear();
  return error;
}

std::optional<LuaError> call_describe(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info,
                                      std::string& out) {
  Job job;
  job.atom = &atom, job.sig = &sig, job.info = &info, job.sentence = &out;
  auto error = protected_call(lua, run_describe, job);
  if (error) out.clear();
  return error;
}

bool set_lua_param(LuaSandbox& lua, const std::string& model, const std::string& param, double value) {
  ModelInfo info;
  info.name = model;
  Job job;
  job.info = &info, job.param = param, job.value = value;
  return !protected_call(lua, set_param, job);
}

}  // namespace spbd::perception
