// The predicate catalog and the reader of its declaration format (stdlib/predicates.txt).
#include "spbd/program/catalog.h"

#include <cctype>

namespace spbd::program {

std::string_view arg_kind_name(ArgKind kind) {
  switch (kind) {
    case ArgKind::Coordinate: return "coordinate";
    case ArgKind::Distance: return "distance";
    case ArgKind::Angle: return "angle";
    case ArgKind::Object: return "object";
    case ArgKind::Direction: return "direction";
    case ArgKind::Bearing: return "bearing";
    case ArgKind::Band: return "band";
  }
  return "?";
}

bool is_numeric(ArgKind kind) {
  return kind == ArgKind::Coordinate || kind == ArgKind::Distance || kind == ArgKind::Angle;
}

std::vector<std::string_view> symbols_of(ArgKind kind) {
  switch (kind) {
    case ArgKind::Direction: return {"front", "back", "left", "right"};
    case ArgKind::Bearing: return {"left", "center", "right"};
    case ArgKind::Band: return {"near", "far"};
    default: return {};
  }
}

namespace {

std::optional<ArgKind> kind_named(std::string_view word) {
  for (ArgKind k : {ArgKind::Coordinate, ArgKind::Distance, ArgKind::Angle, ArgKind::Object,
                    ArgKind::Direction, ArgKind::Bearing, ArgKind::Band})
    if (arg_kind_name(k) == word) return k;
  return std::nullopt;
}

// A cursor over one declaration line.
class LineReader {
 public:
  LineReader(std::string_view line, uint32_t base) : s_(line), base_(base) {}
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
  }
  std::string_view word() {
    skip_space();
    size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
    return s_.substr(b, i_ - b);
  }
  bool eat(char c) {
    skip_space();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  bool eat_str(std::string_view w) {
    skip_space();
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }
  bool done() { skip_space(); return i_ >= s_.size(); }
  std::string_view rest() { skip_space(); return s_.substr(i_); }
  std::string_view take_rest() {
    std::string_view r = rest();
    i_ = s_.size();
    return r;
  }
  uint32_t offset() const { return base_ + static_cast<uint32_t>(i_); }

 private:
  std::string_view s_;
  uint32_t base_;
  size_t i_ = 0;
};

void report(std::vector<syntax::Diagnostic>& ds, uint32_t at, std::string message) {
  ds.push_back({syntax::Severity::Error, at, at + 1, std::move(message), {}});
}

// decl -> NAME "(" [ ARG ":" KIND { "," ARG ":" KIND } ] ")" [ "achieve" COMMAND ] [ "--" summary ]
std::optional<PredicateSignature> read_declaration(LineReader& r, std::vector<syntax::Diagnostic>& ds) {
  PredicateSignature sig;
  sig.name = std::string(r.word());
  if (sig.name.empty()) return report(ds, r.offset(), "expected a predicate name"), std::nullopt;
  if (!r.eat('(')) return report(ds, r.offset(), "expected '(' after '" + sig.name + "'"), std::nullopt;
  while (!r.eat(')')) {
    std::string arg(r.word());
    if (arg.empty() || !r.eat(':'))
      return report(ds, r.offset(), "expected an argument as NAME: KIND, or ')'"), std::nullopt;
    r.skip_space();
    uint32_t at = r.offset();
    auto kind = kind_named(r.word());
    if (!kind)
      return report(ds, at, "unknown kind; the kinds are coordinate, distance, angle, object, "
                            "direction, bearing and band"), std::nullopt;
    sig.args.push_back({arg, *kind});
    if (!r.eat(',') && r.rest().substr(0, 1) != ")")
      return report(ds, r.offset(), "expected ',' or ')'"), std::nullopt;
  }
  if (r.eat_str("achieve")) sig.achieve = std::string(r.word());
  if (r.eat_str("--")) sig.summary = std::string(r.take_rest());
  if (!r.done()) return report(ds, r.offset(), "unexpected text after the declaration"), std::nullopt;
  return sig;
}

}  // namespace

Catalog Catalog::parse(std::string_view text, std::vector<syntax::Diagnostic>& diagnostics) {
  Catalog c;
  uint32_t line_no = 0;
  for (size_t start = 0; start <= text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_no;
    LineReader r(line, static_cast<uint32_t>(start));
    if (!r.done() && r.rest()[0] != '#') {
      if (auto sig = read_declaration(r, diagnostics)) {
        sig->line = line_no;
        if (c.find(sig->name))
          report(diagnostics, static_cast<uint32_t>(start), "predicate '" + sig->name + "' is declared twice");
        c.add(std::move(*sig));
      }
    }
    start = end + 1;
  }
  return c;
}

const Catalog& Catalog::standard() {
  static const Catalog c = [] {
    std::vector<syntax::Diagnostic> ds;
    Catalog parsed = parse(standard_predicates_text(), ds);
    return parsed;  // the build's tests require the embedded text to read cleanly
  }();
  return c;
}

void Catalog::add(PredicateSignature signature) {
  for (auto& p : predicates_)
    if (p.name == signature.name) {
      p = std::move(signature);
      return;
    }
  predicates_.push_back(std::move(signature));
}

const PredicateSignature* Catalog::find(std::string_view name) const {
  for (const auto& p : predicates_)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string_view> Catalog::names() const {
  std::vector<std::string_view> out;
  for (const auto& p : predicates_) out.push_back(p.name);
  return out;
}

}  // namespace spbd::program
