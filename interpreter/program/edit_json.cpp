// The JSON form of the edits: nlohmann-json in, syntax::Edit out, and back.
#include "spbd/program/edit_json.h"

#include <set>

#include <nlohmann/json.hpp>

namespace spbd::program {
namespace {

using syntax::Edit;
using syntax::EditOp;
using nlohmann::json;

// Which keys each operation uses; the others are neither written nor accepted.
struct Keys {
  bool step, atom, args, text, guard, handler, name, how, tasks, arg, replace;
};
Keys keys_of(EditOp op) {
  switch (op) {
    case EditOp::Choose: case EditOp::Unchoose: case EditOp::Add: return {true, true, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    case EditOp::Accept: case EditOp::Discard: return {true, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    case EditOp::SetArgs: return {true, true, true, {}, {}, {}, {}, {}, {}, {}, {}};
    case EditOp::Insert: return {true, {}, {}, true, {}, {}, {}, {}, {}, {}, {}};
    case EditOp::SetBreak: case EditOp::RemoveBreak: case EditOp::RemoveBranch:
      return {true, {}, {}, {}, true, {}, {}, {}, {}, {}, {}};
    case EditOp::AddBranch: return {true, {}, {}, {}, true, true, {}, {}, {}, {}, {}};
    case EditOp::Combine: return {{}, {}, {}, {}, {}, {}, true, true, true, {}, {}};
    case EditOp::Parameterize: return {true, true, {}, {}, {}, {}, true, {}, {}, true, {}};
    case EditOp::Rename: return {{}, {}, {}, {}, {}, {}, true, {}, {}, {}, {}};
    case EditOp::Motor: return {true, {}, {}, {}, {}, {}, true, {}, {}, {}, {}};
    case EditOp::Replace: return {{}, {}, {}, {}, {}, {}, {}, {}, {}, {}, true};
  }
  return {};
}

bool has_task(EditOp op) { return op != EditOp::Combine && op != EditOp::Replace; }

// Reads the object's keys into an Edit; throws std::string naming the key at fault.
class Reader {
 public:
  explicit Reader(const json& j) : j_(j) {}

  Edit read() {
    if (!j_.is_object()) throw std::string("an edit is a JSON object, as in {\"op\": \"accept\", \"task\": \"demo_1\", \"step\": \"3\"}");
    std::string op = string_at("op", true);
    auto kind = syntax::edit_op_named(op);
    if (!kind) throw "unknown op '" + op + "'; the ops are choose, unchoose, accept, set_args, add, discard, insert, "
                     "break, break_not, unbreak, branch, unbranch, combine, param, rename, motor, replace";
    Edit e;
    e.op = *kind;
    Keys k = keys_of(e.op);
    allowed_ = {"op"};
    if (has_task(e.op)) e.task = string_at("task", true);
    bool step_required = e.op != EditOp::SetBreak && e.op != EditOp::RemoveBreak && e.op != EditOp::AddBranch &&
                         e.op != EditOp::RemoveBranch;
    if (k.step) e.step = step_at(step_required);
    if (k.atom) e.atom = string_at("atom", true);
    if (k.args) e.args = string_at("args", true);
    if (k.text) e.text = string_at("text", true);
    if (k.guard) e.guard = string_at("guard", e.op == EditOp::SetBreak || e.op == EditOp::AddBranch);
    if (k.handler) e.handler = string_at("handler", true);
    if (k.name) e.name = string_at(e.op == EditOp::Motor ? "motor" : "name", true);
    if (k.how) e.how = string_at("how", true);
    if (k.tasks) e.tasks = tasks_at();
    if (k.arg) e.arg = static_cast<int>(number_at("arg", false, 1));
    if (e.op == EditOp::SetBreak) e.negate = op == "break_not" || bool_at("negate");
    if (k.replace) {
      e.offset = static_cast<uint32_t>(number_at("offset", true, 0));
      e.old_text = string_at("old", true);
      e.new_text = string_at("new", true);
    }
    for (const auto& [key, value] : j_.items())
      if (!allowed_.count(key)) throw "'" + op + "' takes no key '" + key + "'";
    return e;
  }

 private:
  const json* find(const std::string& key) {
    allowed_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  std::string string_at(const std::string& key, bool required) {
    const json* v = find(key);
    if (!v) {
      if (required) throw "this edit needs \"" + key + "\"";
      return {};
    }
    if (!v->is_string()) throw "\"" + key + "\" must be a string";
    return v->get<std::string>();
  }
  // A step may be sent as "3.2" or as the number 3.
  std::string step_at(bool required) {
    const json* v = find("step");
    if (v && v->is_number_unsigned()) return std::to_string(v->get<uint64_t>());
    allowed_.erase("step");
    return string_at("step", required);
  }
  double number_at(const std::string& key, bool required, double lowest) {
    const json* v = find(key);
    if (!v) {
      if (required) throw "this edit needs \"" + key + "\"";
      return 0;
    }
    if (!v->is_number_unsigned() || v->get<double>() < lowest || v->get<double>() > 4e9)
      throw "\"" + key + "\" must be a whole number" + (lowest > 0 ? " from 1" : "");
    return v->get<double>();
  }
  bool bool_at(const std::string& key) {
    const json* v = find(key);
    if (!v) return false;
    if (!v->is_boolean()) throw "\"" + key + "\" must be true or false";
    return v->get<bool>();
  }
  std::vector<std::string> tasks_at() {
    const json* v = find("tasks");
    if (!v || !v->is_array()) throw std::string("\"tasks\" must be a list of task names, as in [\"a\", \"b\"]");
    std::vector<std::string> out;
    for (const json& t : *v) {
      if (!t.is_string()) throw std::string("\"tasks\" must be a list of task names, as in [\"a\", \"b\"]");
      out.push_back(t.get<std::string>());
    }
    return out;
  }

  const json& j_;
  std::set<std::string> allowed_;
};

}  // namespace

std::string edit_to_json(const Edit& e) {
  json j;
  j["op"] = std::string(syntax::edit_op_name(e.op));
  Keys k = keys_of(e.op);
  if (has_task(e.op)) j["task"] = e.task;
  if (k.step && !e.step.empty()) j["step"] = e.step;
  if (k.atom) j["atom"] = e.atom;
  if (k.args) j["args"] = e.args;
  if (k.text) j["text"] = e.text;
  if (k.guard && !e.guard.empty()) j["guard"] = e.guard;
  if (e.op == EditOp::SetBreak && e.negate) j["negate"] = true;
  if (k.handler) j["handler"] = e.handler;
  if (k.name) j[e.op == EditOp::Motor ? "motor" : "name"] = e.name;
  if (k.how) j["how"] = e.how;
  if (k.tasks) j["tasks"] = e.tasks;
  if (k.arg && e.arg > 0) j["arg"] = e.arg;
  if (k.replace) {
    j["offset"] = e.offset;
    j["old"] = e.old_text;
    j["new"] = e.new_text;
  }
  // Text that is not UTF-8 (a byte the file held) is kept as U+FFFD rather than refused.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

EditFromJson edit_from_json(std::string_view text) {
  EditFromJson out;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.what() reads "[json.exception.parse_error.101] parse error at line 1, column 9: ..."
    std::string why = e.what();
    size_t at = why.find("] ");
    out.error = "this edit is not valid JSON (" + (at == std::string::npos ? why : why.substr(at + 2)) + ")";
    return out;
  }
  try {
    out.edit = Reader(j).read();
  } catch (const std::string& why) {
    out.error = why;
  }
  return out;
}

}  // namespace spbd::program
