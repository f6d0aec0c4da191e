// A model's signature, "near(who: object, what: object)": the kinds of its arguments,
// which say how the host checks an atom's arguments and how to write them as text.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spbd::perception {

enum class Kind { Coordinate, Distance, Angle, Object, Direction, Bearing, Band };

struct Signature {
  std::string name;
  std::vector<std::string> arg_names;
  std::vector<Kind> kinds;
};

// Reads "name(arg: kind, ...)"; nullopt with `error` set when it is not one.
std::optional<Signature> parse_signature(std::string_view text, std::string& error);

bool is_number_kind(Kind kind);
// The words an argument of a symbolic kind may be (front, back, left, right); empty for
// numbers and objects.
const std::vector<std::string>& words_of(Kind kind);
std::string_view kind_name(Kind kind);

}  // namespace spbd::perception
