// The catalog of predicates a program may use: names, argument kinds, how to achieve.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"

namespace spbd::program {

// What an argument of a predicate or command stands for.
enum class ArgKind { Coordinate, Distance, Angle, Object, Direction, Bearing, Band };

std::string_view arg_kind_name(ArgKind kind);
bool is_numeric(ArgKind kind);
// The words a symbolic kind accepts (front, back, ... for Direction); empty for the others.
std::vector<std::string_view> symbols_of(ArgKind kind);

struct ArgSpec {
  std::string name;
  ArgKind kind;
};

struct PredicateSignature {
  std::string name;
  std::vector<ArgSpec> args;
  std::string achieve;  // the command that makes it hold ("goto"), or empty
  std::string summary;  // one line for help and completion
  uint32_t line = 0;    // where it was declared
};

class Catalog {
 public:
  // The standard predicates (stdlib/predicates.txt, embedded at build time).
  static const Catalog& standard();

  // Reads declarations in the format of stdlib/predicates.txt. Mistakes are reported in
  // `diagnostics` (offsets into `text`), and the good lines are kept.
  static Catalog parse(std::string_view text, std::vector<syntax::Diagnostic>& diagnostics);

  // Adds or replaces a declaration (a user's own predicate, say).
  void add(PredicateSignature signature);
  const PredicateSignature* find(std::string_view name) const;
  std::vector<std::string_view> names() const;
  const std::vector<PredicateSignature>& all() const { return predicates_; }

 private:
  std::vector<PredicateSignature> predicates_;
};

// The text of stdlib/predicates.txt as built into this binary.
std::string_view standard_predicates_text();

}  // namespace spbd::program
