#include "perception/signature.h"

#include <cctype>

namespace spbd::perception {

namespace {

constexpr std::string_view kKindNames[] = {"coordinate", "distance", "angle", "object",
                                           "direction", "bearing", "band"};

void skip_space(std::string_view s, size_t& i) {
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
}

std::string_view word(std::string_view s, size_t& i) {
  skip_space(s, i);
  size_t start = i;
  while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
  return s.substr(start, i - start);
}

bool eat(std::string_view s, size_t& i, char c) {
  skip_space(s, i);
  if (i >= s.size() || s[i] != c) return false;
  ++i;
  return true;
}

std::optional<Kind> kind_named(std::string_view name) {
  for (size_t k = 0; k < std::size(kKindNames); ++k)
    if (kKindNames[k] == name) return static_cast<Kind>(k);
  return std::nullopt;
}

}  // namespace

std::optional<Signature> parse_signature(std::string_view text, std::string& error) {
  Signature sig;
  size_t i = 0;
  sig.name = std::string(word(text, i));
  if (sig.name.empty() || std::isdigit(static_cast<unsigned char>(sig.name[0])))
    return error = "a signature begins with the predicate's name, as in \"near(who: object, what: object)\"",
           std::nullopt;
  if (!eat(text, i, '(')) return error = "expected '(' after '" + sig.name + "' in the signature", std::nullopt;
  while (!eat(text, i, ')')) {
    std::string_view arg = word(text, i);
    if (arg.empty() || !eat(text, i, ':'))
      return error = "expected an argument as NAME: KIND, or ')', in the signature", std::nullopt;
    std::string_view kind_text = word(text, i);
    auto kind = kind_named(kind_text);
    if (!kind)
      return error = "unknown kind '" + std::string(kind_text) +
                     "' in the signature; the kinds are coordinate, distance, angle, object, "
                     "direction, bearing and band",
             std::nullopt;
    sig.arg_names.emplace_back(arg);
    sig.kinds.push_back(*kind);
    skip_space(text, i);
    if (!eat(text, i, ',') && (i >= text.size() || text[i] != ')'))
      return error = "expected ',' or ')' in the signature", std::nullopt;
  }
  skip_space(text, i);
  if (i != text.size()) return error = "unexpected text after the signature's ')'", std::nullopt;
  return sig;
}

bool is_number_kind(Kind kind) {
  return kind == Kind::Coordinate || kind == Kind::Distance || kind == Kind::Angle;
}

const std::vector<std::string>& words_of(Kind kind) {
  static const std::vector<std::string> none, directions{"front", "back", "left", "right"},
      bearings{"left", "center", "right"}, bands{"near", "far"};
  switch (kind) {
    case Kind::Direction: return directions;
    case Kind::Bearing: return bearings;
    case Kind::Band: return bands;
    default: return none;
  }
}

std::string_view kind_name(Kind kind) { return kKindNames[static_cast<size_t>(kind)]; }

}  // namespace spbd::perception
