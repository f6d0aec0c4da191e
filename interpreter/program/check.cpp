// check(): builds the program model from the typed views and reports what is wrong.
#include <functional>
#include <numbers>
#include <set>

#include "spbd/program/program.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/views.h"

namespace spbd::program {

using namespace spbd::syntax;

std::string_view motor_state_name(MotorState s) {
  switch (s) {
    case MotorState::Neutral: return "neutral";
    case MotorState::Forward: return "forward";
    case MotorState::Backward: return "backward";
    case MotorState::TurnLeft: return "turn_left";
    case MotorState::TurnRight: return "turn_right";
  }
  return "neutral";
}

const Param* Task::find_param(std::string_view n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

const Task* Program::find(std::string_view n) const {
  for (const auto& t : tasks)
    if (t.name == n) return &t;
  return nullptr;
}

namespace {

SourceRange range(Span s) { return {s.begin, s.end}; }
SourceRange range(const View& v) { return range(v.span()); }

std::optional<MotorState> motor_state_named(std::string_view w) {
  for (int i = 0; i < 5; ++i)
    if (kMotorStates[i] == w) return static_cast<MotorState>(i);
  return std::nullopt;
}

// The argument kinds of the commands written directly (DESIGN.md section 3).
std::vector<ArgSpec> command_args(std::string_view name) {
  if (name == "goto") return {{"x", ArgKind::Coordinate}, {"y", ArgKind::Coordinate}};
  if (name == "turn_to") return {{"a", ArgKind::Angle}};
  if (name == "move_by") return {{"d", ArgKind::Distance}};
  return {{"a", ArgKind::Angle}};  // turn_by
}

std::string arg_names(const std::vector<ArgSpec>& args) {
  std::string s;
  for (const auto& a : args) s += (s.empty() ? "" : ", ") + a.name;
  return s;
}

std::string plural(size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& options) {
  std::string_view near = closest_word(word, options);
  return near.empty() ? "" : "; did you mean '" + std::string(near) + "'?";
}

// "a distance", "an angle".
std::string a_kind(ArgKind kind) {
  std::string name(arg_kind_name(kind));
  return (name.starts_with('a') ? "an " : "a ") + name;
}

// A call of no task whose name is close to a motor state or a command ('forwards',
// 'turnleft', 'go_to') was most likely meant as that step.
std::string like_a_step(std::string_view word) {
  std::vector<std::string_view> motors(std::begin(syntax::kMotorStates), std::end(syntax::kMotorStates));
  std::string_view motor = closest_word(word, motors);
  if (!motor.empty()) return "; did you mean the motor state '" + std::string(motor) + "', as in: " + std::string(motor) + " until ...?";
  std::vector<std::string_view> commands;
  for (const auto& c : syntax::kCommands) commands.push_back(c.name);
  std::string_view command = closest_word(word, commands);
  return command.empty() ? "" : "; did you mean the command '" + std::string(command) + "'?";
}

// How a parameter is used in its task's body: the kind of the first place it stands in.
struct ParamUse {
  ArgKind kind;
  SourceRange where;
};

class Checker {
 public:
  Checker(const SyntaxTree& tree, const Catalog& catalog, std::vector<Diagnostic>& ds)
      : tree_(tree), catalog_(catalog), ds_(ds) {}

  Program run() {
    FileView file(tree_);
    for (TaskView tv : file.tasks()) declare_task(tv);
    for (size_t i = 0; i < views_.size(); ++i) build_task(views_[i], program_.tasks[i]);
    for (size_t i = 0; i < program_.tasks.size(); ++i) check_defaults(program_.tasks[i], uses_[i]);
    for (auto& t : program_.tasks) {
      task_ = &t;  // the caller: its parameters may be passed on
      walk_steps(t.body, [&](Step& s) { if (s.kind == Step::Kind::Call) check_call(s); });
    }
    check_recursion();
    return std::move(program_);
  }

 private:
  // ---- diagnostics ----
  void error(SourceRange r, std::string message, std::vector<Diagnostic::Note> notes = {}) {
    ds_.push_back({Severity::Error, r.begin, r.end, std::move(message), std::move(notes)});
  }
  void warning(SourceRange r, std::string message) {
    ds_.push_back({Severity::Warning, r.begin, r.end, std::move(message), {}});
  }
  std::string where(uint32_t offset) {
    if (!lines_) lines_.emplace("", tree_.text());
    LineCol lc = lines_->locate(offset);
    return std::to_string(lc.line) + ":" + std::to_string(lc.column);
  }

  // ---- tasks ----
  void declare_task(TaskView tv) {
    std::string name(tv.name());
    if (name.empty()) return;
    if (is_motor_state(name) || find_command(name)) {
      // A step that starts with this word is a motor state or a command, never a call.
      error(range(tv.name_span()), "a task cannot be named '" + name + "': it is a " +
                                       (is_motor_state(name) ? "motor state" : "command") + " of the language");
      return;
    }
    for (size_t i = 0; i < program_.tasks.size(); ++i)
      if (program_.tasks[i].name == name) {
        uint32_t first = program_.tasks[i].where.begin;
        error(range(tv.name_span()), "task '" + name + "' is defined twice; the first is at " + where(first),
              {{first, "the first 'task " + name + "' is here"}});
        return;
      }
    Task t;
    t.name = name;
    t.recording = tv.recording();
    t.where = range(tv.name_span());
    t.body.where = range(tv.body());
    for (ParamView pv : tv.params()) declare_param(t, pv);
    views_.push_back(tv);
    uses_.emplace_back();
    program_.tasks.push_back(std::move(t));
  }

  void declare_param(Task& t, ParamView pv) {
    std::string name(pv.name());
    if (t.find_param(name)) {
      error(range(pv.name_span()), "task '" + t.name + "' has two parameters named '" + name + "'");
      return;
    }
    Param p;
    p.name = name;
    p.where = range(pv.name_span());
    if (ValueView v = pv.default_value()) p.default_value = raw_value(v);
    t.params.push_back(std::move(p));
  }

  void build_task(TaskView tv, Task& t) {
    task_ = &t;
    use_ = &uses_[static_cast<size_t>(&t - program_.tasks.data())];
    build_block(tv.body(), t.body);
    if (tv.body() && tv.body().items().empty())
      warning(range(tv.name_span()), "task '" + t.name + "' has no steps; it ends at once");
  }

  void check_defaults(Task& t, const std::map<std::string, ParamUse>& uses) {
    task_ = &t;
    params_allowed_ = false;  // a default is a plain value
    for (Param& p : t.params) {
      auto it = uses.find(p.name);
      if (it == uses.end()) continue;
      p.kind = it->second.kind;
      if (!p.default_value) continue;
      Value v = *p.default_value;
      if (check_kind(v, it->second.kind, "the default of '" + p.name + "'")) *p.default_value = v;  // in SI units
    }
    params_allowed_ = true;
  }

  // ---- blocks and steps ----
  void build_block(BodyView body, Block& b) {
    if (!body) return;
    for (Node item : body.items()) {
      if (item.kind() == NodeKind::Break) {
        if (auto g = build_guard(BreakView(item).guard())) b.breaks.push_back(std::move(*g));
      } else if (item.kind() == NodeKind::Branch) {
        build_branch(BranchView(item), b);
      } else if (auto s = build_step(StepView(item))) {
        b.steps.push_back(std::move(*s));
      }
    }
    if (b.kind == Block::Kind::Or) check_or_children(b);
  }

  void build_branch(BranchView bv, Block& b) {
    auto g = build_guard(bv.guard());
    StepView h = bv.handler();
    if (!g || !h) return;
    auto s = build_step(h);
    if (!s) return;
    b.branches.push_back({std::move(*g), std::make_unique<Step>(std::move(*s)), range(bv)});
  }

  std::optional<Step> build_step(StepView sv) {
    Step s;
    s.where = range(sv);
    switch (sv.kind()) {
      case NodeKind::MotorStep: if (!build_motor(sv, s)) return std::nullopt; break;
      case NodeKind::AchieveStep: if (!build_achieve(sv, s)) return std::nullopt; break;
      case NodeKind::CommandStep: if (!build_command(sv, s)) return std::nullopt; break;
      case NodeKind::CallStep: build_call(CallView(sv.node()), s); break;
      case NodeKind::Block: build_nested_block(BlockView(sv.node()), s); break;
      default: return std::nullopt;
    }
    s.said = s.where;
    if (ProvenanceView pv = sv.provenance()) s.provenance = build_provenance(pv, sv), s.said.end = pv.span().begin;
    return s;
  }

  bool build_motor(StepView sv, Step& s) {
    auto m = motor_state_named(sv.word());
    if (!m) return false;  // the parser has reported the unknown motor state
    s.kind = Step::Kind::Motor;
    s.motor = *m;
    if (GuardView g = sv.guard()) {
      s.until = build_guard(g);
      if (!s.until) return false;
    } else if (*m != MotorState::Neutral) {
      std::string name(sv.word());
      warning(range(sv.word_span()), "'" + name + "' has no 'until': it ends at once, and the robot does not move; say when it ends, as in: " +
                                         name + " until " + (name == "forward" || name == "backward" ? "movedBy(1)" : "turnedBy(90)"));
    }
    return true;
  }

  // One goal, or a place and a heading together (achieve at(x, y) and orientation(a):
  // the goto arrives facing that way).
  bool build_achieve(StepView sv, Step& s) {
    s.kind = Step::Kind::Achieve;
    std::vector<AtomView> atoms = sv.goals();
    if (atoms.empty()) return false;
    std::vector<Guard> goals;
    std::vector<std::string> commands;
    for (AtomView a : atoms) {
      auto g = build_atom(a);
      if (!g) return false;
      const PredicateSignature* sig = catalog_.find(g->predicate);
      if (sig && sig->achieve.empty()) {
        error(range(a.name_span()), "spbd does not know how to achieve '" + sig->name +
                                        "'; 'achieve' works for " + achievable_list() +
                                        ". Use it as a condition instead: forward until " + sig->name + "(...)");
        return false;
      }
      goals.push_back(std::move(*g));
      commands.push_back(sig ? sig->achieve : "");
    }
    if (goals.size() == 1) return s.goal = std::move(goals.front()), true;
    bool place_and_heading = goals.size() == 2 && ((commands[0] == "goto" && commands[1] == "turn_to") ||
                                                   (commands[0] == "turn_to" && commands[1] == "goto"));
    if (!place_and_heading) {
      error(SourceRange{atoms[1].span().begin, atoms.back().span().end},
            "'achieve' with 'and' joins a place and the heading to arrive at, as in: achieve at(1, 2) and orientation(90)");
      return false;
    }
    s.goal.kind = Guard::Kind::And;
    s.goal.where = SourceRange{atoms.front().span().begin, atoms.back().span().end};
    s.goal.operands = std::move(goals);
    return true;
  }

  std::string achievable_list() const {
    std::string s;
    for (const auto& p : catalog_.all())
      if (!p.achieve.empty()) s += (s.empty() ? "" : ", ") + p.name;
    return s;
  }

  bool build_command(StepView sv, Step& s) {
    s.kind = Step::Kind::Command;
    s.name = std::string(sv.word());
    std::vector<ArgSpec> spec = command_args(s.name);
    std::vector<ValueView> vals = sv.values();
    if (!sv.has_arg_parens()) return false;  // reported by the parser
    if (vals.size() != spec.size()) {
      error(range(sv), "'" + s.name + "' takes " + plural(spec.size(), "value") + " (" + arg_names(spec) +
                           "); found " + std::to_string(vals.size()));
      return false;
    }
    bool ok = true;
    for (size_t i = 0; i < vals.size(); ++i) {
      auto v = build_value(vals[i], spec[i].kind, "'" + spec[i].name + "' of '" + s.name + "'");
      if (v) s.values.push_back(std::move(*v));
      else ok = false;
    }
    return ok;
  }

  void build_call(CallView cv, Step& s) {
    s.kind = Step::Kind::Call;
    s.name = std::string(cv.word());
    for (ArgView av : cv.args()) {
      std::string name(av.name());
      ValueView v = av.value();
      if (name.empty() || !v) continue;  // positional: reported by the parser
      if (s.args.count(name)) {
        error(range(av.name_span()), "argument '" + name + "' is given twice");
        continue;
      }
      Value val = raw_value(v);
      if (val.kind == Value::Kind::Symbol && task_->find_param(val.text)) val.kind = Value::Kind::Param;
      val.where = range(av);  // the whole 'name = value', for messages about the argument
      s.args.emplace(name, std::move(val));
    }
  }

  void build_nested_block(BlockView bv, Step& s) {
    s.kind = Step::Kind::Block;
    s.block = std::make_unique<Block>();
    Block& b = *s.block;
    b.where = range(bv);
    switch (bv.block_kind()) {
      case BlockView::Kind::And: b.kind = Block::Kind::Sequence; break;
      case BlockView::Kind::Or: b.kind = Block::Kind::Or; break;
      case BlockView::Kind::Loop: b.kind = Block::Kind::Loop; b.count = loop_count(bv); break;
    }
    build_block(bv.body(), b);
  }

  std::optional<Value> loop_count(BlockView bv) {
    ValueView c = bv.count();
    if (!c) return std::nullopt;
    Value v = raw_value(c);
    if (v.kind == Value::Kind::Symbol && task_->find_param(v.text)) {
      v.kind = Value::Kind::Param;
      return v;
    }
    if (v.kind != Value::Kind::Number) {
      error(v.where, "'" + v.text + "' is not a number or a parameter of task '" + task_->name +
                         "'; write how many times to repeat, as in: loop 3 { ... }");
      return std::nullopt;
    }
    check_count(v, "'loop'");
    return v;
  }

  void check_count(const Value& v, const std::string& what) {
    if (v.number != static_cast<double>(static_cast<long long>(v.number)) || v.number > 1e9)
      error(v.where, "the count of " + what + " must be a whole number, such as 3; found " + v.text);
    else if (v.number == 0)
      error(v.where, "loop 0 never runs its body; remove the loop, or repeat 1 or more times");
    else if (v.number < 0)
      error(v.where, "the count of " + what + " cannot be negative; found " + v.text);
  }

  // or: the first child whose entry condition holds runs; one without ('neutral until G'
  // first) is always eligible, so the children after it can never be chosen.
  void check_or_children(const Block& b) {
    for (size_t i = 0; i + 1 < b.steps.size(); ++i) {
      if (has_entry_condition(b.steps[i])) continue;
      warning(b.steps[i + 1].where,
              "this choice of 'or' is never taken: the one before it, at " + where(b.steps[i].where.begin) +
                  ", has no entry condition (such as 'neutral until clear(front)') and is always chosen");
      return;
    }
  }

  static bool has_entry_condition(const Step& s) {
    if (s.kind == Step::Kind::Motor) return s.motor == MotorState::Neutral && s.until.has_value();
    if (s.kind == Step::Kind::Block && s.block->kind == Block::Kind::Sequence && !s.block->steps.empty())
      return has_entry_condition(s.block->steps.front());
    return false;
  }

  Provenance build_provenance(ProvenanceView pv, StepView sv) {
    Provenance p;
    p.guessed = pv.guessed();
    if (p.guessed) check_guess_has_guard(pv, sv);
    std::vector<ValueView> pose = pv.pose();
    if (pv.has_pose()) {
      bool numbers = pose.size() == 3;
      for (auto& v : pose) numbers = numbers && v.kind() == ValueView::Kind::Number;
      if (!numbers) {
        error(range(pv.pose_span()), "a pose is written @(x, y, angle) with three numbers");
      } else {
        p.has_pose = true;
        p.x = pose[0].number(), p.y = pose[1].number();
        p.yaw = pose[2].number() * std::numbers::pi / 180.0;
      }
    }
    for (AtomView a : pv.seen())
      if (auto g = build_atom(a)) p.seen.push_back(std::move(*g));
    return p;
  }

  // 'guessed' marks a guard (or an achieve's goal) as spbd's guess: without one it marks
  // nothing, and the user would think a guess is waiting for their choice.
  void check_guess_has_guard(ProvenanceView pv, StepView sv) {
    if (sv.kind() == NodeKind::AchieveStep || (sv.kind() == NodeKind::MotorStep && sv.guard())) return;
    std::string what = sv.kind() == NodeKind::MotorStep
                           ? "this step has no guard: add one with 'until', as in: " + std::string(sv.word()) +
                                 " until movedBy(1.0) guessed, or remove 'guessed'"
                           : "a command has no guard to guess: remove 'guessed'";
    error(range(pv.guessed_span()), "'guessed' marks a guessed guard, but " + what);
  }

  // ---- guards ----
  std::optional<Guard> build_guard(GuardView gv) {
    if (!gv) return std::nullopt;
    auto g = build_guard_tree(gv);
    if (g) check_satisfiable(*g);
    return g;
  }

  std::optional<Guard> build_guard_tree(GuardView gv) {
    switch (gv.kind()) {
      case GuardView::Kind::Atom: return build_atom(gv.atom());
      case GuardView::Kind::Paren: {
        auto ops = gv.operands();
        return ops.empty() ? std::nullopt : build_guard_tree(ops[0]);
      }
      case GuardView::Kind::Not: return build_compound(gv, Guard::Kind::Not);
      case GuardView::Kind::And: return build_compound(gv, Guard::Kind::And);
      case GuardView::Kind::Or: return build_compound(gv, Guard::Kind::Or);
      case GuardView::Kind::Broken: return std::nullopt;
    }
    return std::nullopt;
  }

  // a and b and c: one And with three operands (the tree nests them to the left).
  std::optional<Guard> build_compound(GuardView gv, Guard::Kind kind) {
    Guard g;
    g.kind = kind;
    g.where = range(gv);
    for (GuardView op : gv.operands()) {
      auto sub = build_guard_tree(op);
      if (!sub) return std::nullopt;
      if (sub->kind == kind && kind != Guard::Kind::Not && op.kind() != GuardView::Kind::Paren)
        for (auto& o : sub->operands) g.operands.push_back(std::move(o));
      else
        g.operands.push_back(std::move(*sub));
    }
    if (g.operands.empty()) return std::nullopt;
    return g;
  }

  std::optional<Guard> build_atom(AtomView a) {
    std::string name(a.name());
    const PredicateSignature* sig = catalog_.find(name);
    if (!sig) {
      error(range(a.name_span()), "unknown predicate '" + name + "'" + did_you_mean(name, catalog_.names()) +
                                      (closest_word(name, catalog_.names()).empty() ? "; the predicates are " + predicate_list() : ""));
      return std::nullopt;
    }
    std::vector<ValueView> vals = a.args();
    if (vals.size() != sig->args.size()) {
      error(range(a), "'" + name + "' takes " + plural(sig->args.size(), "argument") + " (" +
                          arg_names(sig->args) + "); found " + std::to_string(vals.size()));
      return std::nullopt;
    }
    Guard g;
    g.predicate = name;
    g.where = range(a);
    bool ok = true;
    for (size_t i = 0; i < vals.size(); ++i) {
      auto v = build_value(vals[i], sig->args[i].kind, "'" + sig->args[i].name + "' of '" + name + "'");
      if (v) g.args.push_back(std::move(*v));
      else ok = false;
    }
    if (!ok) return std::nullopt;
    return g;
  }

  std::string predicate_list() const {
    std::string s;
    for (auto n : catalog_.names()) s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
  }

  // A conjunction that asks for an atom and its negation can never hold.
  void check_satisfiable(const Guard& g) {
    if (g.kind == Guard::Kind::And) {
      std::set<std::string> yes, no;
      for (const Guard& o : g.operands) {
        if (o.kind == Guard::Kind::Atom) yes.insert(atom_text(o));
        if (o.kind == Guard::Kind::Not && o.operands[0].kind == Guard::Kind::Atom) no.insert(atom_text(o.operands[0]));
      }
      for (const auto& a : yes)
        if (no.count(a)) {
          error(g.where, "this condition can never hold: it asks for both " + a + " and not " + a);
          return;
        }
    }
    for (const Guard& o : g.operands) check_satisfiable(o);
  }

  static std::string atom_text(const Guard& g) {
    std::string s = g.predicate + "(";
    for (size_t i = 0; i < g.args.size(); ++i) s += (i ? ", " : "") + g.args[i].text;
    return s + ")";
  }

  // ---- values ----
  // A value as written, before its kind is known (parameter defaults, call arguments).
  static Value raw_value(ValueView v) {
    Value out;
    out.text = std::string(v.text());
    out.where = range(v);
    switch (v.kind()) {
      case ValueView::Kind::Number: out.kind = Value::Kind::Number; out.number = v.number(); break;
      case ValueView::Kind::Any: out.kind = Value::Kind::Any; break;
      case ValueView::Kind::Name: out.kind = Value::Kind::Symbol; break;
    }
    return out;
  }

  std::optional<Value> build_value(ValueView vv, ArgKind kind, const std::string& what) {
    Value v = raw_value(vv);
    if (v.kind == Value::Kind::Symbol) {
      if (task_->find_param(v.text)) {
        v.kind = Value::Kind::Param;
        v.unit = kind;
        use_->emplace(v.text, ParamUse{kind, v.where});
        return v;
      }
    }
    if (!check_kind(v, kind, what)) return std::nullopt;
    return v;
  }

  // Is `v` (already in the text's units) a fit for a place of `kind`? Converts to SI.
  bool check_kind(Value& v, ArgKind kind, const std::string& what) {
    v.unit = kind;
    switch (v.kind) {
      case Value::Kind::Param: return true;
      case Value::Kind::Any:
        if (!is_numeric(kind)) return true;
        error(v.where, "'_' (any) cannot stand for a number: give a value for " + what);
        return false;
      case Value::Kind::Number: return check_number(v, kind, what);
      case Value::Kind::Symbol: return check_symbol(v, kind, what);
    }
    return false;
  }

  bool check_number(Value& v, ArgKind kind, const std::string& what) {
    if (kind == ArgKind::Angle) v.number *= std::numbers::pi / 180.0;
    if (is_numeric(kind)) return true;
    if (kind == ArgKind::Object && v.number >= 0 && v.number == static_cast<double>(static_cast<long long>(v.number)))
      return true;  // a fiducial id
    if (kind == ArgKind::Object) {
      error(v.where, "'" + v.text + "' is not an object: give its name, or its fiducial id (a whole number), for " + what);
      return false;
    }
    error(v.where, "'" + v.text + "' is not " + a_kind(kind) + "; " + what + " is one of " + symbol_list(kind));
    return false;
  }

  bool check_symbol(Value& v, ArgKind kind, const std::string& what) {
    if (kind == ArgKind::Object) return true;
    std::vector<std::string_view> symbols = symbols_of(kind);
    for (auto s : symbols)
      if (s == v.text) return true;
    if (is_numeric(kind)) {
      std::vector<std::string_view> params;
      for (const auto& p : task_->params) params.push_back(p.name);
      std::string not_a = params_allowed_ ? "' is not a number or a parameter of task '" + task_->name + "'; "
                                          : "' is not a number; ";
      error(v.where, "'" + v.text + not_a + what + " is " + a_kind(kind) + (params_allowed_ ? did_you_mean(v.text, params) : ""));
      return false;
    }
    error(v.where, "'" + v.text + "' is not " + a_kind(kind) + "; " + what + " is one of " + symbol_list(kind) +
                       did_you_mean(v.text, symbols));
    return false;
  }

  static std::string symbol_list(ArgKind kind) {
    std::string s;
    for (auto w : symbols_of(kind)) s += (s.empty() ? "" : ", ") + std::string(w);
    return s;
  }

  // ---- calls ----
  template <class F>
  static void walk_steps(Block& b, const F& f) {
    for (Step& s : b.steps) walk_step(s, f);
    for (Branch& br : b.branches) walk_step(*br.then, f);
  }
  template <class F>
  static void walk_step(Step& s, const F& f) {
    f(s);
    if (s.kind == Step::Kind::Block) walk_steps(*s.block, f);
  }

  void check_call(Step& s) {
    const Task* callee = program_.find(s.name);
    if (!callee) {
      std::vector<std::string_view> names;
      for (const auto& t : program_.tasks) names.push_back(t.name);
      std::string near = did_you_mean(s.name, names);
      if (near.empty()) near = like_a_step(s.name);
      error(s.where, "unknown task '" + s.name + "'" + near);
      return;
    }
    const auto& uses = uses_[static_cast<size_t>(callee - program_.tasks.data())];
    std::vector<std::string_view> param_names;
    for (const auto& p : callee->params) param_names.push_back(p.name);
    for (auto& [name, value] : s.args) {
      if (!callee->find_param(name)) {
        error(value.where, "task '" + callee->name + "' has no parameter '" + name + "'" +
                               (param_names.empty() ? "; it takes no arguments" : did_you_mean(name, param_names)));
        continue;
      }
      auto it = uses.find(name);
      if (it != uses.end() && value.kind != Value::Kind::Param)
        check_kind(value, it->second.kind, "'" + name + "' of task '" + callee->name + "'");
    }
    for (const auto& p : callee->params)
      if (!p.default_value && !s.args.count(p.name))
        error(s.where, "task '" + callee->name + "' needs a value for '" + p.name + "': " + callee->name + "(" +
                           p.name + " = ...)");
  }

  // A task that calls itself, directly or through others, would never end.
  void check_recursion() {
    std::map<std::string, std::vector<const Step*>> calls;
    for (auto& t : program_.tasks)
      walk_steps(t.body, [&](Step& s) { if (s.kind == Step::Kind::Call) calls[t.name].push_back(&s); });
    std::set<std::string> done;
    std::vector<std::string> path;
    for (const auto& t : program_.tasks) find_cycle(t.name, calls, done, path);
  }

  void find_cycle(const std::string& task, std::map<std::string, std::vector<const Step*>>& calls,
                  std::set<std::string>& done, std::vector<std::string>& path) {
    if (done.count(task) || path.size() > 10000) return;
    path.push_back(task);
    for (const Step* s : calls[task]) {
      auto at = std::find(path.begin(), path.end(), s->name);
      if (at != path.end()) {
        std::string chain;
        for (auto it = at; it != path.end(); ++it) chain += *it + " -> ";
        error(s->where, "task '" + s->name + "' calls itself (" + chain + s->name +
                            "); use 'loop' to repeat a task");
      } else if (program_.find(s->name)) {
        find_cycle(s->name, calls, done, path);
      }
    }
    path.pop_back();
    done.insert(task);
  }

  const SyntaxTree& tree_;
  const Catalog& catalog_;
  std::vector<Diagnostic>& ds_;
  Program program_;
  std::vector<TaskView> views_;
  std::vector<std::map<std::string, ParamUse>> uses_;
  Task* task_ = nullptr;  // the task whose body is being read
  bool params_allowed_ = true;  // may a name stand for a parameter of task_?
  std::map<std::string, ParamUse>* use_ = nullptr;
  std::optional<SourceText> lines_;
};

void sort_by_place(std::vector<Diagnostic>& ds) {
  std::stable_sort(ds.begin(), ds.end(), [](const Diagnostic& a, const Diagnostic& b) { return a.begin < b.begin; });
}

}  // namespace

CheckResult check(std::shared_ptr<const SyntaxTree> tree, const Catalog& catalog) {
  CheckResult r;
  r.program = Checker(*tree, catalog, r.diagnostics).run();
  r.program.tree = std::move(tree);
  sort_by_place(r.diagnostics);
  return r;
}

namespace {

// Of the checks of meaning on text that does not parse, those about tasks the parser
// found nothing wrong in: in a broken task they would only repeat the parser's
// complaints in other words, but one syntax error must not hide an unknown predicate in
// another task. Messages about a broken task ("task 'NAME' ...", from a call of it in a
// clean one) are left out too, since the parser may have lost part of it; after a
// complaint between tasks, where a whole task may be lost, every such message is.
std::vector<Diagnostic> meaning_of_clean_tasks(const ParseResult& parsed, const Catalog& catalog) {
  std::vector<Span> broken;
  std::vector<std::string> broken_names;
  bool outside_tasks = false;  // a complaint between tasks: some task may be lost whole
  std::vector<TaskView> tasks = FileView(*parsed.tree).tasks();
  for (const Diagnostic& d : parsed.diagnostics) {
    auto task = std::find_if(tasks.begin(), tasks.end(), [&](TaskView tv) { return d.begin >= tv.span().begin && d.begin < tv.span().end; });
    if (task == tasks.end()) outside_tasks = true;
    else broken.push_back(task->span()), broken_names.push_back(std::string(task->name()));
  }
  auto in_broken = [&](uint32_t at) {
    return std::any_of(broken.begin(), broken.end(), [&](Span s) { return at >= s.begin && at < s.end; });
  };
  auto about_broken = [&](const std::string& message) {
    if (message.find("task '") == std::string::npos) return false;
    return outside_tasks || std::any_of(broken_names.begin(), broken_names.end(), [&](const std::string& name) {
             return message.find("task '" + name + "'") != std::string::npos;
           });
  };
  std::vector<Diagnostic> meaning;
  CheckResult checked = check(parsed.tree, catalog);
  for (Diagnostic& d : checked.diagnostics)
    if (d.severity == Severity::Error && !in_broken(d.begin) && !about_broken(d.message)) meaning.push_back(std::move(d));
  return meaning;
}

}  // namespace

// The checks of meaning run on the tasks that parse; the rest have the parser's.
CheckResult check_text(std::string text, const Catalog& catalog) {
  ParseResult parsed = parse(std::move(text));
  if (!parsed.ok()) {
    CheckResult r;
    r.program.tree = parsed.tree;
    std::vector<Diagnostic> meaning = meaning_of_clean_tasks(parsed, catalog);
    r.diagnostics = std::move(parsed.diagnostics);
    for (Diagnostic& d : meaning) r.diagnostics.push_back(std::move(d));
    sort_by_place(r.diagnostics);
    return r;
  }
  CheckResult r = check(parsed.tree, catalog);
  if (r.program.tasks.empty())
    r.diagnostics.push_back({Severity::Warning, 0, 0, "this file has no tasks yet; write one as: task NAME { ... }", {}});
  return r;
}

}  // namespace spbd::program
