// Between Perception and the Lua models: the `model` and `tune` functions Lua code
// calls, the frame and context as Lua tables, and calls of a model's test, observe and
// draw with their answers checked. Everything that touches the Lua state runs inside the
// sandbox's protected calls, so that a memory error is an error, never an abort.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "perception/lua_sandbox.h"
#include "perception/perception_impl.h"

namespace spbd::perception {

// Defines the globals `model` and `tune` for Lua code to declare and tune models.
std::optional<LuaError> install_declarations(LuaSandbox& lua, Perception::Impl* impl);

// Makes the frame and context the `frame` and `ctx` that models are given.
std::optional<LuaError> push_frame_tables(LuaSandbox& lua, const robot::SensorFrame& frame,
                                          const Context& context, const std::array<double, 4>& reach);

struct TestAnswer {
  bool holds = false;
  std::optional<LuaError> error;
};
TestAnswer call_test(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info);
std::optional<LuaError> call_observe(LuaSandbox& lua, const Signature& sig, const ModelInfo& info,
                                     std::vector<std::vector<Arg>>& out);
std::optional<LuaError> call_draw(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info,
                                  std::vector<Shape>& out);
// The model's sentence for the atom ("" when it has no describe()).
std::optional<LuaError> call_describe(LuaSandbox& lua, const Atom& atom, const Signature& sig, const ModelInfo& info,
                                      std::string& out);
// Sets the parameter in the table the Lua model is given.
bool set_lua_param(LuaSandbox& lua, const std::string& model, const std::string& param, double value);

}  // namespace spbd::perception
