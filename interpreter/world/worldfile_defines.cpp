// Resolving defines: chains to a built-in type, inheritance, and limits on bad expansions.
#include "world/worldfile_defines.h"

#include <algorithm>

#include "spbd/syntax/diagnostic.h"

namespace spbd::world {
namespace {

struct Builtin {
  std::string_view name;
  WfKind kind;
  bool legacy = false;  // gone from Stage 4, so that a define of the name hides nothing there
};
// Stage 4's model types (libstage/typetable.cc), the entities that are not models, and the
// older laser, loadcell, fiducialfinder and ptz.
constexpr Builtin kBuiltins[] = {
    {"model", WfKind::Model},           {"actuator", WfKind::Model},
    {"blinkenlight", WfKind::Model},    {"blobfinder", WfKind::Model},
    {"bumper", WfKind::Model},          {"camera", WfKind::Model},
    {"fiducial", WfKind::Model},        {"gripper", WfKind::Model},
    {"lightindicator", WfKind::Model},  {"position", WfKind::Model},
    {"ranger", WfKind::Model},          {"block", WfKind::Block},
    {"sensor", WfKind::Sensor},         {"window", WfKind::Section},
    {"gui_interface", WfKind::Section}, {"laser", WfKind::Model, true},
    {"loadcell", WfKind::Model, true},  {"fiducialfinder", WfKind::Model, true},
    {"ptz", WfKind::Model, true},
};

const Builtin* builtin(std::string_view type) {
  for (const auto& b : kBuiltins)
    if (b.name == type) return &b;
  return nullptr;
}

std::string arrow_path(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " -> ") + n;
  return out;
}

std::string_view kind_name(WfKind kind) {
  switch (kind) {
    case WfKind::Model: return "model";
    case WfKind::Block: return "block";
    case WfKind::Sensor: return "sensor";
    case WfKind::Section: return "section";
  }
  return "model";
}

}  // namespace

std::optional<WfKind> builtin_kind(std::string_view type) {
  if (const Builtin* b = builtin(type)) return b->kind;
  return std::nullopt;
}

WfDefines::WfDefines(WfReport& report, std::function<std::string(const std::string&, uint32_t)> where,
                     std::map<std::string, const WfDefine*> all)
    : report_(report), where_(std::move(where)), all_(std::move(all)) {}

// A define is checked for a cycle when it is made: a cycle needs its last define.
void WfDefines::add(const WfDefine& d) {
  const std::string& file = d.body.file;
  if (auto it = visible_.find(d.name); it != visible_.end()) {
    report_.warning(file, d.offset,
                    "'" + d.name + "' is defined again; Stage keeps the first define (" +
                        where_(it->second->body.file, it->second->offset) + ")");
    return;
  }
  if (const Builtin* b = builtin(d.name); b && !b->legacy)
    report_.warning(file, d.offset, "define '" + d.name + "' hides Stage's own type '" + d.name + "'");
  visible_.emplace(d.name, &d);
  std::vector<std::string> path{d.name};
  for (std::string_view t = d.body.type; path.size() <= kMaxChain;) {
    path.emplace_back(t);
    if (t == d.name) {
      error(file, d.body.offset, "define '" + d.name + "' inherits from itself: " + arrow_path(path));
      cyclic_.insert(&d);
      return;
    }
    auto it = visible_.find(t);
    if (it == visible_.end()) return;
    t = it->second->body.type;
  }
}

std::optional<WfEntity> WfDefines::instantiate(const WfWrittenEntity& written) {
  return build(written, nullptr, 0);
}

// The defines from a type down to the built-in type at the end of its chain.
std::optional<WfDefines::Chain> WfDefines::chain_of(const WfWrittenEntity& written) {
  Chain chain{{written.type}, {}};
  for (auto it = visible_.find(written.type); it != visible_.end();
       it = visible_.find(chain.lineage.back())) {
    const WfDefine* d = it->second;
    if (cyclic_.count(d)) return std::nullopt;  // reported where it was defined
    if (std::count(chain.defines.begin(), chain.defines.end(), d)) {
      error(written.file, written.offset, "the defines under '" + written.type + "' make a cycle");
      return std::nullopt;
    }
    if (chain.defines.size() >= kMaxChain) {
      error(
          written.file, written.offset,
          "'" + written.type + "' is more than " + std::to_string(kMaxChain) + " defines from a Stage type");
      return std::nullopt;
    }
    chain.defines.push_back(d);
    chain.lineage.push_back(d->body.type);
  }
  if (builtin_kind(chain.lineage.back())) return chain;
  unknown_type(written, chain);
  return std::nullopt;
}

// At the word that names the type: the model's own, or the parent in the define that fails.
void WfDefines::unknown_type(const WfWrittenEntity& written, const Chain& chain) {
  const std::string& type = chain.lineage.back();
  const WfWrittenEntity& at = chain.defines.empty() ? written : chain.defines.back()->body;
  std::string message = "unknown model type '" + type + "'";
  if (!chain.defines.empty()) message += " (the parent of define '" + chain.defines.back()->name + "')";
  if (auto later = all_.find(type); later != all_.end()) {
    message += ": its define comes later (" + where_(later->second->body.file, later->second->offset) +
               "), and Stage needs a define before its use";
  } else {
    std::vector<std::string_view> names;
    for (const auto& b : kBuiltins) names.push_back(b.name);
    for (const auto& [name, d] : visible_) names.push_back(name);
    if (auto near = syntax::closest_word(type, names); !near.empty())
      message += "; did you mean '" + std::string(near) + "'?";
  }
  error(at.file, at.offset, message);
}

// Stage builds blocks and sensors into the model around them, and a window is the GUI's.
bool WfDefines::placed_well(const WfWrittenEntity& w, WfKind kind, std::string_view base,
                            const Around* around) {
  std::string what = w.type == base ? "'" + w.type + "'" : "'" + w.type + "' (a " + std::string(base) + ")";
  std::string problem;
  if (!around && kind == WfKind::Block)
    problem = "a block belongs inside a model, not at the top level";
  else if (!around && kind == WfKind::Sensor)
    problem = "a sensor belongs inside a ranger, not at the top level";
  else if (!around)
    return true;
  else if (around->kind != WfKind::Model)
    problem = "a " + std::string(kind_name(around->kind)) + " holds no models: " + what +
              " cannot be inside '" + std::string(around->type) + "'";
  else if (kind == WfKind::Section)
    problem = what + " belongs at the top level, not inside a model";
  else if (kind == WfKind::Sensor && around->base != "ranger")
    problem = "a sensor belongs inside a ranger, not inside '" + std::string(around->type) + "' (a " +
              std::string(around->base) + ")";
  if (problem.empty()) return true;
  error(w.file, w.offset, problem);
  return false;
}

// define a model ( a() ) would make models inside models for ever.
bool WfDefines::expands_forever(const WfWrittenEntity& w, const Chain& chain) {
  for (const WfDefine* d : chain.defines) {
    if (std::find(expanding_.begin(), expanding_.end(), d) == expanding_.end()) continue;
    error(w.file, w.offset,
          w.type == d->name
              ? "define '" + d->name + "' holds a model of its own type, which would expand for ever"
              : "define '" + d->name + "' holds a model of type '" + w.type + "', which is a kind of '" +
                    d->name + "', so it would expand for ever");
    return true;
  }
  return false;
}

std::optional<WfEntity> WfDefines::build(const WfWrittenEntity& w, const Around* around, int depth) {
  if (models_ > kMaxModels) return std::nullopt;
  std::optional<Chain> chain = chain_of(w);
  if (!chain || expands_forever(w, *chain)) return std::nullopt;
  WfKind kind = *builtin_kind(chain->lineage.back());
  if (!placed_well(w, kind, chain->lineage.back(), around)) return std::nullopt;
  if (depth >= kMaxWfNesting) {
    error(w.file, w.offset,
          "models nested more than " + std::to_string(kMaxWfNesting) + " deep, defines expanded");
    return std::nullopt;
  }
  if (++models_ > kMaxModels) {
    error(w.file, w.offset,
          "more than " + std::to_string(kMaxModels) + " models, defines expanded: the rest are not made");
    return std::nullopt;
  }
  WfEntity e{w.type, chain->lineage, w.properties, {}, w.file, w.offset};
  for (const WfDefine* d : chain->defines)
    e.properties.insert(e.properties.end(), d->body.properties.begin(), d->body.properties.end());
  build_children(e, kind, *chain, w, depth);
  return e;
}

// The defines' models first, the base-most define's first (Stage parses the define bodies
// from the built-in type up), then the model's own.
void WfDefines::build_children(WfEntity& e, WfKind kind, const Chain& chain, const WfWrittenEntity& w,
                               int depth) {
  const std::string type = e.type, base = e.base();
  Around here{type, base, kind};
  auto add = [&](const WfWrittenEntity& child) {
    if (auto c = build(child, &here, depth + 1)) e.children.push_back(std::move(*c));
  };
  for (auto d = chain.defines.rbegin(); d != chain.defines.rend(); ++d) {
    expanding_.push_back(*d);
    for (const auto& child : (*d)->body.children) add(child);
    expanding_.pop_back();
  }
  for (const auto& child : w.children) add(child);
}

}  // namespace spbd::world
