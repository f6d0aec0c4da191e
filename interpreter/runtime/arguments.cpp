// Arguments typed by a user (spbd run --arg, the REPL's run), as playback binds them;
// the predicates a program may name.
#include <charconv>
#include <numbers>

#include "spbd/runtime/playback.h"

namespace spbd::runtime {

std::optional<program::Value> argument_value(const program::Task& task, const std::string& name,
                                             const std::string& text, std::string& error) {
  const program::Param* param = task.find_param(name);
  if (!param) {
    std::string names;
    for (const program::Param& p : task.params) names += (names.empty() ? "" : ", ") + p.name;
    error = "the task " + task.name + " has no parameter '" + name + "'" +
            (names.empty() ? " (it has none)" : " (its parameters: " + names + ")");
    return std::nullopt;
  }
  program::ArgKind kind = param->kind.value_or(program::ArgKind::Distance);
  program::Value v;
  v.text = text;
  v.unit = kind;
  double number = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (ec == std::errc() && end == text.data() + text.size() && !text.empty()) {
    if (!program::is_numeric(kind)) {
      error = "the parameter '" + name + "' is " + std::string(program::arg_kind_name(kind)) + ", not a number";
      return std::nullopt;
    }
    v.kind = program::Value::Kind::Number;
    v.number = kind == program::ArgKind::Angle ? number * std::numbers::pi / 180 : number;
    return v;
  }
  if (program::is_numeric(kind)) {
    error = "the parameter '" + name + "' takes a number (" + std::string(program::arg_kind_name(kind)) +
            "), not '" + text + "'";
    return std::nullopt;
  }
  v.kind = text == "_" ? program::Value::Kind::Any : program::Value::Kind::Symbol;
  auto words = program::symbols_of(kind);
  bool fits = words.empty() || text == "_";
  for (std::string_view w : words) fits = fits || w == text;
  if (!fits) {
    error = "'" + text + "' is not a " + std::string(program::arg_kind_name(kind));
    return std::nullopt;
  }
  return v;
}

program::Catalog catalog_of(const perception::Perception& perception) {
  program::Catalog catalog = program::Catalog::standard();
  std::vector<syntax::Diagnostic> ignored;  // the models' signatures were checked when declared
  program::Catalog models = program::Catalog::parse(perception.catalog_text(), ignored);
  for (const program::PredicateSignature& s : models.all())
    if (!catalog.find(s.name)) catalog.add(s);
  return catalog;
}

}  // namespace spbd::runtime
