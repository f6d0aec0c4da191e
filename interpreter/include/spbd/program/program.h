// The checked program model: tasks, steps, guards, parameters, in SI units, each
// element with the place in the text it came from. Built by check() from a syntax tree.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spbd/program/catalog.h"
#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/tree.h"

namespace spbd::program {

// Offsets into the source text (see syntax::SourceText::locate for line:col).
struct SourceRange {
  uint32_t begin = 0;
  uint32_t end = 0;
};

// An argument as the program holds it: numbers in SI units (metres, radians), names of
// symbols or objects, a parameter of the enclosing task, or '_' (any).
struct Value {
  enum class Kind { Number, Symbol, Param, Any };
  Kind kind = Kind::Number;
  double number = 0;    // Number: SI units
  std::string text;     // as written ("90", "front", "side", "_")
  ArgKind unit = ArgKind::Distance;  // what the place it stands in expects
  SourceRange where;
};

struct Guard {
  enum class Kind { Atom, And, Or, Not };
  Kind kind = Kind::Atom;
  std::string predicate;        // Atom
  std::vector<Value> args;      // Atom
  std::vector<Guard> operands;  // And/Or: two or more; Not: one
  SourceRange where;
};

enum class MotorState { Neutral, Forward, Backward, TurnLeft, TurnRight };
std::string_view motor_state_name(MotorState s);

// Where and in what state a demonstration saw a transition (kept for the editor).
struct Provenance {
  bool guessed = false;          // the guard is spbd's guess ('guessed'), not the user's choice
  bool has_pose = false;
  double x = 0, y = 0, yaw = 0;  // metres, radians
  std::vector<Guard> seen;       // atoms observed but not chosen
};

struct Step;
struct Branch;

// A sequence of steps with the break conditions and branches that watch over it.
struct Block {
  enum class Kind { Sequence, Or, Loop };
  Kind kind = Kind::Sequence;
  std::optional<Value> count;  // Loop: times to repeat; none = forever
  std::vector<Step> steps;
  std::vector<Guard> breaks;
  std::vector<Branch> branches;
  SourceRange where;
};

struct Step {
  enum class Kind { Motor, Achieve, Command, Call, Block };
  Kind kind = Kind::Motor;
  MotorState motor = MotorState::Neutral;  // Motor
  std::optional<Guard> until;              // Motor: none = pass at once
  Guard goal;                              // Achieve: one atom
  std::string name;                        // Command: goto/turn_to/...; Call: the task
  std::vector<Value> values;               // Command arguments
  std::map<std::string, Value> args;       // Call arguments, by parameter name
  std::unique_ptr<Block> block;            // Block
  std::optional<Provenance> provenance;
  SourceRange where;
  SourceRange said;  // the step without its provenance (@(...), guessed, seen { }): what a trace shows
};

struct Branch {
  Guard when;
  std::unique_ptr<Step> then;
  SourceRange where;
};

struct Param {
  std::string name;
  std::optional<Value> default_value;  // in SI units, like every value
  std::optional<ArgKind> kind;         // of the first place it is used in; none if unused
  SourceRange where;
};

struct Task {
  std::string name;
  std::vector<Param> params;
  std::optional<std::string> recording;  // from "..."
  Block body;
  SourceRange where;
  const Param* find_param(std::string_view name) const;
};

struct Program {
  std::vector<Task> tasks;
  std::shared_ptr<const syntax::SyntaxTree> tree;  // the text it was built from
  const Task* find(std::string_view name) const;
};

struct CheckResult {
  Program program;
  std::vector<syntax::Diagnostic> diagnostics;  // errors and warnings, in order
  bool ok() const { return !syntax::has_errors(diagnostics); }
};

// Builds the program model from a parsed tree and checks it: unknown tasks, arguments
// and predicates, missing arguments, duplicates, recursion, wrong kinds of values,
// bad loop counts, conditions that can never hold. The tree should have parsed cleanly;
// parts the parser could not read are skipped.
CheckResult check(std::shared_ptr<const syntax::SyntaxTree> tree,
                  const Catalog& catalog = Catalog::standard());

// Parse, then (if the text parsed cleanly) check; an empty file is an error too.
CheckResult check_text(std::string text, const Catalog& catalog = Catalog::standard());

}  // namespace spbd::program
