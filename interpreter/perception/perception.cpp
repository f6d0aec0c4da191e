// Perception: the models' host. Loads the Lua models into the sandbox, keeps what they
// declared, checks the atoms it is asked about, and answers through the native twin
// where there is one, else through Lua.
#include "spbd/perception/perception.h"

#include <lua.hpp>

#include "perception/lua_bridge.h"
#include "perception/perception_impl.h"
#include "perception/signature.h"
#include "perception/standard_models.h"
#include "spbd/storage/files.h"

namespace spbd::perception {

namespace {

constexpr size_t kMaxModelFileBytes = size_t{16} << 20;

ModelError error_from(const LuaError& e, std::string predicate) {
  return {std::move(predicate), e.file, e.line, e.message};
}

ModelError atom_error(const Atom& atom, std::string message) {
  return {atom.predicate, {}, 0, std::move(message)};
}

std::string object_names(const Context& ctx) {
  std::string names;
  for (const WorldObject& o : ctx.objects) names += (names.empty() ? "" : ", ") + o.name;
  return names;
}

// Whether an object argument names something: "robot", '_', an object, a fiducial id.
std::optional<std::string> check_object(const Arg& arg, const Context& ctx) {
  if (arg.kind == Arg::Kind::Any) return std::nullopt;
  if (arg.kind == Arg::Kind::Number) {
    if (arg.number >= 1 && arg.number <= 1e9 && arg.number == static_cast<double>(static_cast<long>(arg.number)))
      return std::nullopt;
    return "a fiducial id is a whole number from 1 up, not " + std::to_string(arg.number);
  }
  if (arg.word == "robot") return std::nullopt;
  for (const WorldObject& o : ctx.objects)
    if (o.name == arg.word) return std::nullopt;
  if (ctx.objects.empty()) return "there is no object named '" + arg.word + "': this world has no objects";
  return "there is no object named '" + arg.word + "' (the objects: " + object_names(ctx) + ")";
}

std::optional<std::string> check_arg(const Arg& arg, Kind kind, const Context& ctx) {
  if (is_number_kind(kind)) {
    if (arg.kind == Arg::Kind::Number) return std::nullopt;
    return "expected a number (" + std::string(kind_name(kind)) + ")";
  }
  if (kind == Kind::Object) return check_object(arg, ctx);
  if (arg.kind == Arg::Kind::Any) return std::nullopt;
  const auto& words = words_of(kind);
  if (arg.kind == Arg::Kind::Word)
    for (const std::string& w : words)
      if (w == arg.word) return std::nullopt;
  std::string list;
  for (const std::string& w : words) list += (list.empty() ? "" : ", ") + w;
  return "expected one of " + list + " or _";
}

}  // namespace

Perception::Impl::Impl(const Options& options)
    : options_(options),
      lua_(SandboxLimits{options.limits.instructions, options.limits.evaluation_memory,
                         options.limits.total_memory}) {
  lua_.on_print([this](std::string_view line) { printed_.emplace_back(line); });
  if (auto e = install_declarations(lua_, this)) errors_.push_back(error_from(*e, {}));
}

void Perception::Impl::load_all() {
  for (const EmbeddedFile& f : standard_models())
    if (auto e = lua_.run(f.text, f.path)) errors_.push_back(error_from(*e, {}));
  for (const std::string& path : options_.model_files) {
    storage::ReadResult read = storage::read_file(path, kMaxModelFileBytes);
    if (!read.text) {
      errors_.push_back({{}, {}, 0, read.error});
      continue;
    }
    if (auto e = lua_.run(*read.text, path)) errors_.push_back(error_from(*e, {}));
  }
  for (size_t i = 0; i < infos_.size(); ++i) set_up_native(i);
}

// The native twin answers for a model only while the model is the standard one.
void Perception::Impl::set_up_native(size_t i) {
  ModelInfo& info = infos_[i];
  bool standard = info.file == "stdlib/models/" + info.name + ".lua";
  natives_[i] = options_.native && standard ? native_twin(info.name) : nullptr;
  info.native = natives_[i] != nullptr;
  if (natives_[i]) natives_[i]->configure(info.params);
}

void Perception::Impl::declared(Declaration d) {
  for (size_t i = 0; i < infos_.size(); ++i) {
    if (infos_[i].name != d.info.name) continue;
    infos_[i] = std::move(d.info);
    signatures_[i] = std::move(d.signature);
    return;
  }
  infos_.push_back(std::move(d.info));
  signatures_.push_back(std::move(d.signature));
  natives_.emplace_back();
}

std::optional<size_t> Perception::Impl::index_of(std::string_view name) const {
  for (size_t i = 0; i < infos_.size(); ++i)
    if (infos_[i].name == name) return i;
  return std::nullopt;
}

void Perception::Impl::tuned(size_t i, const std::string& param, double value) {
  ++looks_;  // earlier verdicts were made with the old value
  infos_[i].params[param] = value;
  if (natives_[i]) natives_[i]->configure(infos_[i].params);
}

void Perception::Impl::look(const robot::SensorFrame& frame, const Context& context) {
  frame_ = &frame;
  context_ = &context;
  ++looks_;
  scene_.emplace(frame, context, beams_);
  lua_frame_ready_ = false;
}

std::optional<ModelError> Perception::Impl::check(const Atom& atom, size_t i) const {
  if (!scene_) return atom_error(atom, "there is no sensor frame to look at yet");
  const Signature& sig = signatures_[i];
  if (atom.args.size() != sig.kinds.size())
    return atom_error(atom, atom.predicate + " takes " + std::to_string(sig.kinds.size()) + " argument" +
                                (sig.kinds.size() == 1 ? "" : "s") + ", not " + std::to_string(atom.args.size()));
  for (size_t k = 0; k < atom.args.size(); ++k)
    if (auto why = check_arg(atom.args[k], sig.kinds[k], *context_))
      return atom_error(atom, "argument " + std::to_string(k + 1) + " (" + sig.arg_names[k] + "): " + *why);
  return std::nullopt;
}

std::optional<ModelError> Perception::Impl::push_lua_frame() {
  if (lua_frame_ready_ && lua_frame_origin_ == context_->origin.changes()) return std::nullopt;
  if (auto e = push_frame_tables(lua_, *frame_, *context_, scene_->reach)) return error_from(*e, {});
  lua_frame_ready_ = true;
  lua_frame_origin_ = context_->origin.changes();
  return std::nullopt;
}

size_t AtomHash::operator()(const Atom& atom) const {
  size_t h = std::hash<std::string>()(atom.predicate);
  for (const Arg& a : atom.args) {
    size_t k = a.kind == Arg::Kind::Number ? std::hash<double>()(a.number)
               : a.kind == Arg::Kind::Word ? std::hash<std::string>()(a.word)
                                           : 0x9e3779b9u;
    h ^= k + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  return h;
}

Verdict Perception::Impl::test(const Atom& atom) {
  if (!scene_) return evaluate(atom);
  unsigned long origin = context_->origin.changes();
  auto found = verdicts_.find(atom);
  if (found != verdicts_.end() && found->second.look == looks_ && found->second.origin == origin)
    return found->second.verdict;
  Verdict v = evaluate(atom);
  if (found != verdicts_.end()) {
    found->second = {v, looks_, origin};
  } else {
    if (verdicts_.size() >= 4096) verdicts_.clear();  // a program of generated atoms
    verdicts_.emplace(atom, CachedVerdict{v, looks_, origin});
  }
  return v;
}

Verdict Perception::Impl::evaluate(const Atom& atom) {
  auto i = index_of(atom.predicate);
  if (!i) return {false, atom_error(atom, "there is no model of the predicate '" + atom.predicate + "'")};
  if (auto e = check(atom, *i)) return {false, e};
  if (natives_[*i]) return {natives_[*i]->test(atom.args, *scene_), std::nullopt};
  if (auto e = push_lua_frame()) return {false, e};
  auto answer = call_test(lua_, atom, signatures_[*i], infos_[*i]);
  if (!answer.error) return {answer.holds, std::nullopt};
  return {false, error_from(*answer.error, atom.predicate)};
}

Observation Perception::Impl::observe() {
  Observation out;
  if (!scene_) return out;
  for (size_t i = 0; i < infos_.size(); ++i) {
    std::vector<std::vector<Arg>> tuples;
    if (natives_[i]) {
      natives_[i]->observe(*scene_, tuples);
    } else {
      if (auto e = push_lua_frame()) return out.errors.push_back(*e), out;
      if (auto e = call_observe(lua_, signatures_[i], infos_[i], tuples)) {
        out.errors.push_back(error_from(*e, infos_[i].name));
        continue;
      }
    }
    for (auto& args : tuples) out.atoms.push_back({infos_[i].name, std::move(args)});
  }
  return out;
}

std::vector<Shape> Perception::Impl::draw(const Atom& atom, std::vector<ModelError>* errors) {
  auto report = [&](ModelError e) {
    if (errors) errors->push_back(std::move(e));
    return std::vector<Shape>{};
  };
  auto i = index_of(atom.predicate);
  if (!i) return report(atom_error(atom, "there is no model of the predicate '" + atom.predicate + "'"));
  if (auto e = check(atom, *i)) return report(*e);
  if (auto e = push_lua_frame()) return report(*e);
  std::vector<Shape> shapes;
  if (auto e = call_draw(lua_, atom, signatures_[*i], infos_[*i], shapes)) return report(error_from(*e, atom.predicate));
  return shapes;
}

std::string Perception::Impl::describe(const Atom& atom, std::vector<ModelError>* errors) {
  auto report = [&](ModelError e) {
    if (errors) errors->push_back(std::move(e));
    return std::string();
  };
  auto i = index_of(atom.predicate);
  if (!i) return report(atom_error(atom, "there is no model of the predicate '" + atom.predicate + "'"));
  size_t wanted = signatures_[*i].kinds.size();  // no frame, no objects: the number of arguments alone
  if (atom.args.size() != wanted)
    return report(atom_error(atom, atom.predicate + " takes " + std::to_string(wanted) + " argument" + (wanted == 1 ? "" : "s") +
                                       ", not " + std::to_string(atom.args.size())));
  std::string sentence;
  if (auto e = call_describe(lua_, atom, signatures_[*i], infos_[*i], sentence)) return report(error_from(*e, atom.predicate));
  return sentence;
}

bool Perception::Impl::tune(std::string_view predicate, std::string_view param, double value) {
  auto i = index_of(predicate);
  if (!i || !infos_[*i].params.count(std::string(param))) return false;
  if (!set_lua_param(lua_, infos_[*i].name, std::string(param), value)) return false;
  tuned(*i, std::string(param), value);
  return true;
}

// --- the public face ---------------------------------------------------------------

Perception::Created Perception::create(const Options& options) {
  auto impl = std::make_unique<Impl>(options);
  impl->load_all();
  Created created;
  created.errors = impl->errors();
  if (created.errors.empty()) created.perception.emplace(Perception(std::move(impl)));
  return created;
}

Perception::Perception(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Perception::~Perception() = default;
Perception::Perception(Perception&&) noexcept = default;
Perception& Perception::operator=(Perception&&) noexcept = default;

const std::vector<ModelInfo>& Perception::models() const { return impl_->infos(); }

const ModelInfo* Perception::find(std::string_view predicate) const {
  auto i = impl_->index_of(predicate);
  return i ? &impl_->infos()[*i] : nullptr;
}

std::string Perception::catalog_text() const {
  std::string out;
  for (const ModelInfo& m : models())
    out += m.signature + (m.achieve ? "  achieve " + *m.achieve : "") + "\n";
  return out;
}

void Perception::look(const robot::SensorFrame& frame, const Context& context) { impl_->look(frame, context); }
Verdict Perception::test(const Atom& atom) { return impl_->test(atom); }
Observation Perception::observe() { return impl_->observe(); }
std::vector<Shape> Perception::draw(const Atom& atom, std::vector<ModelError>* errors) {
  return impl_->draw(atom, errors);
}
std::string Perception::describe(const Atom& atom, std::vector<ModelError>* errors) {
  return impl_->describe(atom, errors);
}

std::optional<std::string> Perception::achieve(std::string_view predicate) const {
  const ModelInfo* m = find(predicate);
  return m ? m->achieve : std::nullopt;
}

bool Perception::tune(std::string_view predicate, std::string_view param, double value) {
  return impl_->tune(predicate, param, value);
}

std::vector<std::string> Perception::take_printed() { return impl_->take_printed(); }

}  // namespace spbd::perception
