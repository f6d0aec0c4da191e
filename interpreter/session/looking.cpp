// What the session's robot perceives and shows: predicate queries as typed, the facts
// that hold now, the state of things, and the overhead view.
#include <cmath>
#include <numbers>

#include "session/session_impl.h"
#include "spbd/syntax/views.h"
#include "spbd/world/overhead_view.h"

namespace spbd::session {

namespace {

// "task query { neutral until " + atom + " }": checked against the models' catalog.
constexpr std::string_view kQueryBefore = "task query { neutral until ";

// The atom as typed, numbers in SI units (the text's angles are degrees).
perception::Atom atom_of(const syntax::AtomView& typed, const program::Catalog& catalog) {
  perception::Atom atom{std::string(typed.name()), {}};
  const program::PredicateSignature* sig = catalog.find(atom.predicate);
  std::vector<syntax::ValueView> values = typed.args();
  for (size_t k = 0; k < values.size(); ++k) {
    const syntax::ValueView& v = values[k];
    bool angle = sig && k < sig->args.size() && sig->args[k].kind == program::ArgKind::Angle;
    if (v.kind() == syntax::ValueView::Kind::Number)
      atom.args.push_back(perception::Arg::of(angle ? v.number() * std::numbers::pi / 180 : v.number()));
    else if (v.kind() == syntax::ValueView::Kind::Any) atom.args.push_back(perception::Arg::any());
    else atom.args.push_back(perception::Arg::of(std::string(v.text())));
  }
  return atom;
}

bool matches(const perception::Atom& pattern, const perception::Atom& seen) {
  if (pattern.predicate != seen.predicate || pattern.args.size() != seen.args.size()) return false;
  for (size_t k = 0; k < pattern.args.size(); ++k)
    if (pattern.args[k].kind != perception::Arg::Kind::Any && !(pattern.args[k] == seen.args[k])) return false;
  return true;
}

bool has_any(const perception::Atom& atom) {
  for (const perception::Arg& a : atom.args)
    if (a.kind == perception::Arg::Kind::Any) return true;
  return false;
}

}  // namespace

// The latest frame, from where the last motor state or command began (while
// demonstrating: where the recorder's current motor state began).
void Session::Impl::look() {
  frame = robot().sense();
  if (demo) return perception.look(frame, demo->recorder->context());
  context.origin.follow(perception::best_pose(frame));
  perception.look(frame, context);
}

Reply Session::query(const std::string& typed, const TypedAt& at) {
  std::string text = std::string(kQueryBefore) + typed + " }\n";
  program::CheckResult checked = program::check_text(text, impl_->catalog);
  // A query may leave any argument open, numbers too: ? orientation(_) says which.
  std::erase_if(checked.diagnostics, [](const syntax::Diagnostic& d) {
    return d.message.find("cannot stand for a number") != std::string::npos;
  });
  if (!checked.ok()) return failure(impl_->render_typed(checked.diagnostics, kQueryBefore.size(), typed, at));
  syntax::GuardView guard = syntax::StepView(syntax::FileView(*checked.program.tree).tasks().at(0).body().items().at(0)).guard();
  if (guard.kind() != syntax::GuardView::Kind::Atom)
    return failure(at.name + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                   ": error: ask one predicate at a time, as in: ? near(robot, _)");
  perception::Atom atom = atom_of(guard.atom(), impl_->catalog);
  impl_->look();
  const perception::ModelInfo* model = impl_->perception.find(atom.predicate);
  perception::Observation seen = impl_->perception.observe();
  std::string holding;
  for (const perception::Atom& a : seen.atoms)
    if (matches(atom, a) || (!has_any(atom) && a.predicate == atom.predicate))
      holding += "  " + perception::to_text(a, model) + "\n";
  for (const perception::ModelError& e : seen.errors) holding += e.text() + "\n";
  if (has_any(atom)) return {true, holding.empty() ? "nothing: no " + typed + " holds\n" : holding};
  perception::Verdict v = impl_->perception.test(atom);
  if (v.error) return failure(v.error->text());
  std::string answer = v.holds ? "yes" : "no";
  return {true, answer + (holding.empty() ? "\n" : "; now:\n" + holding)};
}

Reply Session::facts() {
  impl_->look();
  perception::Observation seen = impl_->perception.observe();
  std::string out;
  for (const perception::Atom& a : seen.atoms) out += perception::to_text(a, impl_->perception.find(a.predicate)) + "\n";
  for (const perception::ModelError& e : seen.errors) out += e.text() + "\n";
  return {seen.errors.empty(), out.empty() ? "nothing holds\n" : out};
}

Reply Session::show() const {
  std::string out = "robot " + impl_->backend->description().name + " at " + runtime::pose_text(pose()) +
                    " after " + number_text(time()) + " s\n";
  out += "tasks: ";
  std::vector<std::string> names = task_names();
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  out += names.empty() ? "none\n" : "\n";
  if (impl_->demo) {
    const demo::Recording& r = impl_->demo->recorder->recording();
    out += "demonstrating: recording to " + impl_->demo->path + " (" + std::to_string(r.transitions.size()) +
           " transitions, " + std::to_string(r.commands.size()) + " commands so far)\n";
    for (const demo::WaypointAhead& w : impl_->demo->driver->waypoints_ahead())
      out += "  heading for waypoint " + std::to_string(w.index) + " at (" + number_text(w.point.x) + ", " +
             number_text(w.point.y) + ")\n";
  }
  if (impl_->playback) {
    out += "running:\n";
    for (const std::string& w : impl_->playback->where()) out += "  " + w + "\n";
  }
  size_t from = impl_->trace_lines.size() > 5 ? impl_->trace_lines.size() - 5 : 0;
  if (from < impl_->trace_lines.size()) out += "last trace lines:\n";
  for (size_t i = from; i < impl_->trace_lines.size(); ++i) out += impl_->trace_lines[i] + "\n";
  return {true, out};
}

Reply Session::render(const std::string& png_path) const {
  world::ViewOptions view;
  view.trails = {impl_->trail};
  const world::Simulator* sim = impl_->backend->simulator();
  if (!sim) return failure("no overhead view to draw: the robot is " + impl_->backend->label() + ", not simulated");
  std::string error = world::save_png(world::render_overhead(*sim, view).image, png_path);
  if (!error.empty()) return failure(error);
  return {true, "drew " + png_path + "\n"};
}

}  // namespace spbd::session
