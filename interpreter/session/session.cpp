// The session's world and document: opening, loading, saving, checking, formatting,
// and defining tasks exactly as typed.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "session/session_impl.h"
#include "spbd/perception/world_objects.h"
#include "spbd/runtime/playback.h"
#include "spbd/storage/files.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/views.h"

namespace spbd::session {

namespace {

constexpr size_t kMaxTaskFileBytes = size_t{64} << 20;

// The tasks of a parsed text, with their byte ranges.
struct TaskText {
  std::string name;
  syntax::Span span;
};

std::vector<TaskText> tasks_of(const syntax::SyntaxTree& tree) {
  std::vector<TaskText> out;
  for (syntax::TaskView t : syntax::FileView(tree.root()).tasks()) out.push_back({std::string(t.name()), t.span()});
  return out;
}

// The errors of the document that lie in the tasks just defined from `typed`, placed in
// `typed` (where the user can see them).
std::vector<syntax::Diagnostic> errors_in(const program::CheckResult& checked, const std::vector<TaskText>& defined,
                                          const std::string& typed) {
  std::vector<syntax::Diagnostic> out;
  for (const TaskText& placed : tasks_of(*checked.program.tree)) {
    auto given = std::find_if(defined.begin(), defined.end(), [&](const TaskText& d) { return d.name == placed.name; });
    if (given == defined.end()) continue;
    for (syntax::Diagnostic d : checked.diagnostics) {
      if (d.severity != syntax::Severity::Error || d.begin < placed.span.begin || d.begin >= placed.span.end) continue;
      uint32_t shift = given->span.begin;
      d.begin = d.begin - placed.span.begin + shift;
      d.end = std::min<uint32_t>(d.end - placed.span.begin + shift, static_cast<uint32_t>(typed.size()));
      out.push_back(std::move(d));
    }
  }
  return out;
}

}  // namespace

Reply failure(std::string text) {
  if (!text.empty() && text.back() != '\n') text += '\n';
  return {false, std::move(text)};
}

std::string number_text(double n) {
  char buf[48];
  if (std::abs(n) >= 1e9) return std::snprintf(buf, sizeof buf, "%.6g", n), std::string(buf);
  std::snprintf(buf, sizeof buf, "%.2f", std::abs(n) < 0.005 ? 0.0 : n);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

Session::Impl::Impl(Options o, std::unique_ptr<Backend> b, perception::Perception p)
    : options(std::move(o)), backend(std::move(b)), perception(std::move(p)), catalog(runtime::catalog_of(perception)) {
  context.robot = &robot().description();
  context.objects = backend->objects();
  context.map = backend->map();
  context.origin.begin(perception::best_pose(robot().sense()));
  recheck();
}

void Session::Impl::recheck() {
  ++version;
  checked = std::make_shared<const program::CheckResult>(program::check_text(text, catalog));
}

namespace {

// The standard models and the user's files; nullopt, with the errors in `reply`, if one fails.
std::optional<perception::Perception> open_models(const Options& options, Reply& reply) {
  perception::Options models;
  models.model_files = options.model_files;
  auto created = perception::Perception::create(models);
  std::string errors;
  for (const perception::ModelError& e : created.errors) errors += e.text() + "\n";
  reply = {created.perception.has_value(), errors};
  return std::move(created.perception);
}

}  // namespace

// The models first, then the robot: a mistake in a model is said before a world is loaded.
std::unique_ptr<Session> Session::open(const Options& options, Reply& reply) {
  std::optional<perception::Perception> models = open_models(options, reply);
  if (!models) return nullptr;
  BackendOptions bo;
  bo.robot = options.robot;
  bo.ros_topics = options.ros_topics;
  bo.map_topic = options.map_topic;
  bo.world = options.world;
  bo.start = options.start;
  bo.seed = options.seed;
  std::string said;
  std::unique_ptr<Backend> backend = open_backend(bo, said);
  reply.text += said;
  if (!backend) return reply.ok = false, nullptr;
  auto impl = std::make_unique<Impl>(options, std::move(backend), std::move(*models));
  return std::unique_ptr<Session>(new Session(std::move(impl)));
}

std::unique_ptr<Session> Session::open(std::unique_ptr<Backend> backend, const Options& options, Reply& reply) {
  if (!backend) return reply = failure("no robot to drive: the backend is null"), nullptr;
  std::optional<perception::Perception> models = open_models(options, reply);
  if (!models) return nullptr;
  auto impl = std::make_unique<Impl>(options, std::move(backend), std::move(*models));
  return std::unique_ptr<Session>(new Session(std::move(impl)));
}

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Session::~Session() = default;

Reply Session::load(const std::string& path) {
  storage::ReadResult read = storage::read_file(path, kMaxTaskFileBytes);
  if (!read.text) return failure(read.error);
  impl_->stop_playback();
  impl_->path = path;
  impl_->text = std::move(*read.text);
  impl_->undos.clear();
  impl_->recheck();
  Reply r = check();
  size_t n = task_names().size();
  r.text = "loaded " + path + " (" + std::to_string(n) + (n == 1 ? " task)\n" : " tasks)\n") + r.text;
  return r;
}

Reply Session::open(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) || ec) return load(path);
  impl_->stop_playback();
  impl_->path = path;
  impl_->text.clear();
  impl_->undos.clear();
  impl_->recheck();
  return {true, "new file " + path + ": it is written when you save\n"};
}

Reply Session::save(const std::string& path) {
  std::string to = path.empty() ? impl_->path : path;
  if (to.empty()) return failure("save where? the session has no file yet: save FILE.task");
  std::string error = storage::save_atomically(to, impl_->text);
  if (!error.empty()) return failure(error);
  impl_->path = to;
  return {true, "saved " + to + "\n"};
}

Reply Session::check() const {
  const auto& ds = impl_->checked->diagnostics;
  syntax::SourceText source(impl_->path.empty() ? "session" : impl_->path, impl_->text);
  std::string text = syntax::render_all(ds, source);
  if (impl_->text.empty()) return {true, "no tasks yet: type one (task name { ... }) or load FILE.task\n"};
  return {impl_->checked->ok(), text.empty() ? "no problems\n" : text};
}

Reply Session::formatted() const {
  if (impl_->text.empty()) return {true, "no tasks yet\n"};
  if (!impl_->checked->program.tree) return failure("nothing to format");
  std::optional<std::string> text = syntax::format(*impl_->checked->program.tree);
  if (!text) return failure("the text has syntax errors; check shows them");
  return {true, *text};
}

Reply Session::define(const std::string& typed, const TypedAt& at) {
  syntax::ParseResult parsed = syntax::parse(typed);
  if (!parsed.ok()) return failure(impl_->render_typed(parsed.diagnostics, 0, typed, at));
  std::vector<TaskText> defined = tasks_of(*parsed.tree);
  if (defined.empty()) return failure(at.name + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                                      ": error: expected a task definition: task name { ... }");
  impl_->stop_playback();
  std::string& doc = impl_->text;
  std::string before = doc;
  std::string said;
  for (const TaskText& d : defined) {
    std::string body = typed.substr(d.span.begin, d.span.end - d.span.begin);
    syntax::ParseResult current = syntax::parse(doc);
    std::optional<syntax::Span> old;
    for (const TaskText& t : tasks_of(*current.tree))
      if (t.name == d.name) old = t.span;
    if (old) {
      doc.replace(old->begin, old->end - old->begin, body);
    } else {
      if (!doc.empty() && doc.back() != '\n') doc += '\n';
      if (!doc.empty()) doc += '\n';
      doc += body + "\n";
    }
    said += (old ? "redefined " : "defined ") + d.name + "\n";
  }
  impl_->recheck();
  std::vector<syntax::Diagnostic> in_typed = errors_in(*impl_->checked, defined, typed);
  if (!in_typed.empty()) {  // the text given is wrong: the document stays as it was
    doc = std::move(before);
    impl_->recheck();
    return failure(impl_->render_typed(in_typed, 0, typed, at) + "nothing was defined\n");
  }
  Reply problems = check();
  if (!impl_->checked->ok()) return failure(said + problems.text);
  return {true, said};
}


Reply Session::edit(const std::vector<std::string>& words) {
  syntax::ParsedEdit parsed = syntax::parse_edit_command(words);
  if (!parsed.edit) return failure(parsed.error);
  return impl_->apply(*parsed.edit);
}

Reply Session::Impl::apply(const syntax::Edit& edit) {
  syntax::EditOutcome out = syntax::apply_edit(text, edit);
  std::string name = path.empty() ? "session" : path;
  if (!out.ok())
    return failure(out.at_text ? syntax::render(out.error, syntax::SourceText(name, text))
                               : name + ": error: " + out.error.message);
  stop_playback();
  std::string hunk = syntax::change_hunk(text, out.result->change, name);
  undos.push_back({out.result->undo, out.result->summary});
  text = out.result->text;
  recheck();
  return {true, out.result->summary + "\n" + hunk};
}

Reply Session::undo() {
  if (impl_->undos.empty()) return failure("nothing to undo");
  syntax::EditOutcome out = syntax::apply_change(impl_->text, impl_->undos.back().change);
  if (!out.ok()) return failure("the text has changed since that edit; it cannot be undone");
  impl_->stop_playback();
  std::string said = "undid: " + impl_->undos.back().summary + "\n";
  impl_->undos.pop_back();
  impl_->text = out.result->text;
  impl_->recheck();
  return {true, said};
}

const std::string& Session::path() const { return impl_->path; }
const std::string& Session::text() const { return impl_->text; }

std::vector<std::string> Session::task_names() const {
  std::vector<std::string> names;
  if (impl_->checked->program.tree)
    for (const TaskText& t : tasks_of(*impl_->checked->program.tree)) names.push_back(t.name);
  return names;
}

std::vector<std::string> Session::predicate_names() const {
  std::vector<std::string> names;
  for (const perception::ModelInfo& m : impl_->perception.models()) names.push_back(m.name);
  return names;
}

// The fragment placed where it was typed (blank lines, then the line it was typed in),
// so that a diagnostic's line and column are those of the typed line.
std::string Session::Impl::render_typed(const std::vector<syntax::Diagnostic>& ds, size_t fragment_begin,
                                        const std::string& fragment, const TypedAt& at) const {
  size_t lines_before = static_cast<size_t>(std::max(at.line - 1, 0));
  std::string line = at.typed.empty() ? fragment : at.typed;
  size_t column = at.typed.empty() ? 0 : static_cast<size_t>(std::max(at.column - 1, 0));
  std::string placed = std::string(lines_before, '\n') + line;
  syntax::SourceText source(at.name, placed);
  std::string out;
  for (syntax::Diagnostic d : ds) {
    auto shift = [&](uint32_t offset) {
      long o = static_cast<long>(offset) - static_cast<long>(fragment_begin);
      return static_cast<uint32_t>(std::clamp<long>(o, 0, static_cast<long>(fragment.size())) + lines_before + column);
    };
    d.begin = shift(d.begin), d.end = shift(d.end);
    for (auto& n : d.notes) n.offset = shift(n.offset);
    out += syntax::render(d, source);
  }
  return out;
}

}  // namespace spbd::session
