// Compiling a recording to .task text, with a guessed guard on every step (the rules
// and their reasons: docs/demonstration.md).
#include "spbd/demo/compile.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>

#include "spbd/syntax/lexer.h"
#include "spbd/syntax/token.h"

namespace spbd::demo {
namespace {

using perception::Arg;
using perception::Atom;

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.00"
  return s;
}

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

// Degrees in (-180, 180].
double heading_degrees(double yaw) {
  double d = std::remainder(degrees(yaw), 360.0);
  return d == -180 ? 180 : d;
}

std::string pose_text(const robot::Pose2D& p) {
  return "@(" + fixed(p.x, 2) + ", " + fixed(p.y, 2) + ", " + fixed(heading_degrees(p.yaw), 0) + ")";
}

// Distances to 5 cm (half of at()'s tolerance: what a user would have meant by a run
// of 1.02 m is 1 m), short ones to 1 cm; never 0.
double round_distance(double d) {
  double step = d >= 0.1 ? 0.05 : 0.01;
  return std::max(std::round(d / step) * step, 0.01);
}

// Angles to 5 degrees (orientation()'s tolerance); never 0.
double round_degrees(double a) { return std::max(std::round(a / 5) * 5, 1.0); }

const ObservedAtom* find(const Transition& t, const std::function<bool(const Atom&)>& wanted) {
  for (const ObservedAtom& o : t.observed)
    if (wanted(o.atom)) return &o;
  return nullptr;
}

bool is_word(const Arg& a, std::string_view w) { return a.kind == Arg::Kind::Word && a.word == w; }

// An object a guard may name: a name, or a readable fiducial id (0 is unreadable).
bool nameable(const Arg& a) { return (a.kind == Arg::Kind::Word && a.word != "_") || (a.kind == Arg::Kind::Number && a.number != 0); }

bool same_object(const Arg& a, const Arg& b) { return a == b; }

std::string arg_text(const Arg& a) {
  if (a.kind == Arg::Kind::Word) return a.word;
  if (a.kind == Arg::Kind::Any) return "_";
  return fixed(a.number, 0);
}

const ObservedAtom* spotted_center(const Transition& t) {
  return find(t, [](const Atom& a) {
    return a.predicate == "objectSpotted" && a.args.size() == 2 && nameable(a.args[0]) && is_word(a.args[1], "center");
  });
}

double measured(const Transition& t, std::string_view predicate) {
  const ObservedAtom* o = find(t, [&](const Atom& a) {
    return a.predicate == predicate && a.args.size() == 1 && a.args[0].kind == Arg::Kind::Number;
  });
  return o ? o->atom.args[0].number : 0;
}

// The guess: the guard's text, and the observed atom it stands for (left out of seen).
struct Guess {
  std::string guard;
  const ObservedAtom* from = nullptr;
  std::string why;
  std::string drop_predicate;  // an observed predicate the guard replaces (at, movedBy, turnedBy)
};

Guess guess_run(const Recording& r, size_t index) {
  const Transition& t = r.transitions[index];
  std::string side = t.from == MotorState::Forward ? "front" : "back";
  if (const ObservedAtom* a = find(t, [&](const Atom& x) { return x.predicate == "adjacent" && x.args.size() == 1 && is_word(x.args[0], side); }))
    return {"adjacent(" + side + ")", a, "the run ended against something on the robot's " + side, {}};
  if (t.from == MotorState::Forward && t.to == MotorState::Neutral)
    if (const ObservedAtom* s = spotted_center(t))
      if (const ObservedAtom* n = find(t, [&](const Atom& x) {
            return x.predicate == "near" && x.args.size() == 2 && is_word(x.args[0], "robot") && same_object(x.args[1], s->atom.args[0]);
          }))
        return {"near(robot, " + arg_text(s->atom.args[0]) + ")", n, "the robot stopped near the object straight ahead", {}};
  double d = round_distance(measured(t, "movedBy"));
  return {"movedBy(" + fixed(d, 2) + ")", nullptr, "a straight run: its length, rounded to 5 cm", "movedBy"};
}

Guess guess_turn(const Recording& r, size_t index) {
  const Transition& t = r.transitions[index];
  const ObservedAtom* s = spotted_center(t);
  // An object already straight ahead when the turn began is not what it turned for.
  bool before = false;
  if (s && index > 0)
    before = find(r.transitions[index - 1], [&](const Atom& x) { return x == s->atom; }) != nullptr;
  if (s && !before)
    return {"objectSpotted(" + arg_text(s->atom.args[0]) + ", center)", s, "the turn ended facing an object", {}};
  double a = round_degrees(degrees(measured(t, "turnedBy")));
  return {"turnedBy(" + fixed(a, 0) + ")", nullptr, "a turn: its angle, rounded to 5 degrees", "turnedBy"};
}

// A value as the user typed it, to 0.01: "90", "45.5".
std::string typed(double v) {
  std::string s = fixed(v, 2);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

// The live command under which the state that transition `index` ends began (the
// transition before it began that state), if any.
const GivenCommand* commanding(const Recording& r, size_t index) {
  if (index == 0) return nullptr;
  const std::optional<size_t>& c = r.transitions[index - 1].command;
  return c && *c < r.commands.size() ? &r.commands[*c] : nullptr;
}

// A motion the user commanded: the command's own predicate, with its own value, for
// the motion it asked for; a motor state held by command: what the motion measured. An
// object seen by chance on the way is never the guess. Nullopt for another command (a
// goto's, a stop) or a state the command did not ask for.
std::optional<Guess> guess_commanded(const Recording& r, size_t index) {
  const GivenCommand* c = commanding(r, index);
  if (!c) return std::nullopt;
  const Transition& t = r.transitions[index];
  bool run = t.from == MotorState::Forward || t.from == MotorState::Backward;
  bool turn = t.from == MotorState::TurnLeft || t.from == MotorState::TurnRight;
  double arg = c->args.empty() ? 0 : c->args[0];
  if (c->name == "move_by" && run)
    return Guess{"movedBy(" + fixed(std::abs(arg), 2) + ")", nullptr, "the user commanded a run of " + typed(arg) + " m: that run", "movedBy"};
  if (c->name == "turn_by" && turn)
    return Guess{"turnedBy(" + typed(std::abs(degrees(arg))) + ")", nullptr,
                 "the user commanded a turn of " + typed(degrees(arg)) + " degrees: that turn", "turnedBy"};
  if (c->name == "turn_to" && turn) {
    double heading = std::round(heading_degrees(arg) * 100) / 100;
    if (heading <= -180) heading = 180;  // a heading of 180 read back a hair past it
    return Guess{"orientation(" + typed(heading) + ")", nullptr,
                 "the user commanded a turn to " + typed(heading) + " degrees: that heading", "orientation"};
  }
  if (c->name != program::motor_state_name(t.from)) return std::nullopt;
  if (run)
    return Guess{"movedBy(" + fixed(round_distance(measured(t, "movedBy")), 2) + ")", nullptr,
                 "the user held " + c->name + ": the run's length, rounded to 5 cm", "movedBy"};
  return Guess{"turnedBy(" + fixed(round_degrees(degrees(measured(t, "turnedBy"))), 0) + ")", nullptr,
               "the user held " + c->name + ": the turn's angle, rounded to 5 degrees", "turnedBy"};
}

std::string seen_text(const Transition& t, const Guess& g) {
  std::string out;
  for (const ObservedAtom& o : t.observed) {
    if (&o == g.from || o.atom.predicate == g.drop_predicate) continue;
    out += " " + o.text;
  }
  return out.empty() ? "" : " seen {" + out + " }";
}

// A step without a guard has nothing guessed, and `guessed` would be an error there.
std::string step_text(const Transition& t, const std::string& head, const Guess& g, bool guessed = true) {
  return head + " " + pose_text(t.pose) + (guessed ? " guessed" : "") + seen_text(t, g);
}

}  // namespace

GuessedStep guess_step(const Recording& r, size_t index) {
  const Transition& t = r.transitions.at(index);
  bool by_goto = r.header.driven_by == DrivenBy::Waypoints ||
                 (t.command && *t.command < r.commands.size() && r.commands[*t.command].name == "goto");
  if (by_goto && t.waypoint && *t.waypoint < r.header.waypoints.size()) {
    robot::Point2D w = r.header.waypoints[*t.waypoint];
    Guess g{"", nullptr, "", "at"};
    return {step_text(t, "achieve at(" + fixed(w.x, 2) + ", " + fixed(w.y, 2) + ")", g), true,
            "the robot reached a waypoint the user pointed at: at() of that point, achieved by a planned goto"};
  }
  if (t.from == MotorState::Neutral)
    return {step_text(t, "neutral", Guess{}, false), false,
            index == 0 ? "a start from rest waits for nothing (Section V)"
                       : "a pause: standing still, the robot waited for nothing its sensors show"};
  bool run = t.from == MotorState::Forward || t.from == MotorState::Backward;
  std::optional<Guess> commanded = by_goto ? std::nullopt : guess_commanded(r, index);
  Guess g = commanded ? *commanded : run ? guess_run(r, index) : guess_turn(r, index);
  std::string head = std::string(program::motor_state_name(t.from)) + " until " + g.guard;
  if (by_goto) return {step_text(t, head, g), false, "on the way to a waypoint: goto plans its own way (" + g.why + ")"};
  return {step_text(t, head, g), true, g.why};
}

std::string compile(const Recording& r, const std::string& name, const std::string& recording_path) {
  std::string escaped;
  for (char c : recording_path) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  std::string body;
  for (size_t i = 0; i < r.transitions.size(); ++i)
    if (GuessedStep s = guess_step(r, i); s.kept) body += "  " + s.text + "\n";
  std::string head = "task " + name + " from \"" + escaped + "\" ";
  return body.empty() ? head + "{}\n" : head + "{\n" + body + "}\n";
}

std::optional<std::string> bad_task_name(const std::string& name) {
  std::vector<syntax::Token> tokens = syntax::lex(name);
  if (name.empty() || tokens.size() != 2 || tokens[0].kind != syntax::TokenKind::Ident)
    return "'" + name + "' is not a name a task can have: letters, digits and '_', beginning with a letter, not a keyword";
  if (syntax::is_motor_state(name) || syntax::find_command(name) || name == "guessed")
    return "'" + name + "' is a word of the language (a motor state, a command or a keyword), not a task name";
  return std::nullopt;
}

std::string path_from_task(const std::string& recording, const std::string& task_file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path rec = fs::weakly_canonical(fs::absolute(recording, ec), ec);
  fs::path folder = fs::weakly_canonical(fs::absolute(task_file, ec), ec).parent_path();
  fs::path relative = rec.lexically_relative(folder);
  return ec || relative.empty() ? recording : relative.generic_string();
}

std::string task_name_for(const std::string& recording_path) {
  std::string stem = recording_path.substr(recording_path.find_last_of("/\\") + 1);
  if (size_t dot = stem.find('.'); dot != std::string::npos) stem.resize(dot);
  std::string name;
  for (char c : stem) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) name = "demo_" + name;
  return bad_task_name(name) ? "demo_" + name : name;
}

std::vector<std::optional<size_t>> match_steps(const Recording& r, const std::vector<StepPose>& steps) {
  auto matches = [&](size_t i, const StepPose& p) {
    const robot::Pose2D& q = r.transitions[i].pose;
    return std::abs(std::stod(fixed(q.x, 2)) - p.x) < 0.006 && std::abs(std::stod(fixed(q.y, 2)) - p.y) < 0.006 &&
           std::abs(std::remainder(std::stod(fixed(heading_degrees(q.yaw), 0)) - p.degrees, 360.0)) < 0.6;
  };
  std::vector<std::optional<size_t>> out;
  size_t from = 0;
  for (const StepPose& p : steps) {
    std::optional<size_t> found;
    for (size_t i = from; i < r.transitions.size() && !found; ++i)
      if (matches(i, p)) found = i;
    for (size_t i = 0; i < from && !found; ++i)  // out of order: a step the user moved
      if (matches(i, p)) found = i;
    if (found && *found >= from) from = *found + 1;
    out.push_back(found);
  }
  return out;
}

std::vector<std::optional<size_t>> match_task(const Recording& r, const program::Task& task) {
  std::vector<StepPose> poses;
  std::vector<size_t> which;
  for (size_t i = 0; i < task.body.steps.size(); ++i) {
    const std::optional<program::Provenance>& p = task.body.steps[i].provenance;
    if (!p || !p->has_pose) continue;
    poses.push_back({p->x, p->y, degrees(p->yaw)});
    which.push_back(i);
  }
  std::vector<std::optional<size_t>> matched = match_steps(r, poses);
  std::vector<std::optional<size_t>> out(task.body.steps.size());
  for (size_t k = 0; k < which.size(); ++k) out[which[k]] = matched[k];
  return out;
}

size_t restore_position(const std::vector<std::optional<size_t>>& matches, size_t index) {
  size_t at = 0;
  for (size_t i = 0; i < matches.size(); ++i)
    if (matches[i] && *matches[i] < index) at = i + 1;
  return at;
}

}  // namespace spbd::demo
