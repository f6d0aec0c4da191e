// The session for a graphical front end (the studio): the whole text replaced at once,
// edits in their JSON form, and the document, the world and the robot as JSON.
#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>

#include "session/session_impl.h"
#include "spbd/program/catalog.h"
#include "spbd/program/edit_json.h"
#include "spbd/world/overhead_view.h"
#include "world/png.h"

namespace spbd::session {

namespace {

using nlohmann::json;

double degrees(double radians) { return radians * 180 / std::numbers::pi; }

// A pose as the text writes it: metres, degrees; rounded so that the JSON stays short.
json pose_json(double x, double y, double yaw) {
  auto round = [](double v, double unit) { return std::round(v / unit) * unit; };
  return {{"x", round(x, 0.001)}, {"y", round(y, 0.001)}, {"a", round(degrees(yaw), 0.01)}};
}

robot::Point2D to_world(robot::Pose2D p, robot::Point2D q) {
  double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return {p.x + c * q.x - s * q.y, p.y + s * q.x + c * q.y};
}

json points_json(const std::vector<robot::Point2D>& points) {
  json out = json::array();
  for (robot::Point2D q : points) out.push_back({std::round(q.x * 1000) / 1000, std::round(q.y * 1000) / 1000});
  return out;
}

// The waypoints ahead as {"index", "x", "y"}: the index is what /api/demo/repoint takes.
json waypoints_json(const std::vector<demo::WaypointAhead>& ahead) {
  json out = json::array();
  auto mm = [](double v) { return std::round(v * 1000) / 1000; };
  for (const demo::WaypointAhead& w : ahead)
    out.push_back({{"index", w.index}, {"x", mm(w.point.x)}, {"y", mm(w.point.y)}});
  return out;
}

// The smallest change that turns `before` into `after`: their common ends left alone.
syntax::TextChange change_between(const std::string& before, const std::string& after) {
  size_t head = 0;
  while (head < before.size() && head < after.size() && before[head] == after[head]) ++head;
  size_t tail = 0;
  while (tail < before.size() - head && tail < after.size() - head &&
         before[before.size() - 1 - tail] == after[after.size() - 1 - tail])
    ++tail;
  return {static_cast<uint32_t>(head), before.substr(head, before.size() - head - tail),
          after.substr(head, after.size() - head - tail)};
}

// Reads the checked document's text and places: what document_json() reports.
class DocumentWriter {
 public:
  // `say` gives an atom's sentence for a person ("" for none).
  using Say = std::function<std::string(const program::Guard&)>;
  DocumentWriter(const std::string& name, const std::string& text, Say say)
      : source_(name, text), text_(text), say_(std::move(say)) {}

  json place(uint32_t offset) const {
    syntax::LineCol lc = source_.locate(offset);
    return {{"line", lc.line}, {"col", lc.column}};
  }

  json diagnostic(const syntax::Diagnostic& d) const {
    const char* severity = d.severity == syntax::Severity::Error ? "error"
                           : d.severity == syntax::Severity::Warning ? "warning" : "note";
    syntax::LineCol from = source_.locate(d.begin), to = source_.locate(d.end);
    return {{"severity", severity}, {"message", d.message}, {"line", from.line}, {"col", from.column},
            {"end_line", to.line}, {"end_col", to.column}, {"begin", d.begin}, {"end", d.end},
            {"text", syntax::render(d, source_)}};
  }

  json task(const program::Task& t) const {
    json params = json::array();
    for (const program::Param& p : t.params)
      params.push_back({{"name", p.name}, {"default", p.default_value ? json(p.default_value->text) : json()}});
    json out = {{"name", t.name}, {"params", params}, {"begin", t.where.begin}, {"end", t.where.end}};
    out.update(place(t.where.begin));
    if (t.recording) out["recording"] = *t.recording;
    out["steps"] = json::array();
    block(t.body, "", out["steps"]);
    watches(t.body, out);
    return out;
  }

 private:
  std::string written(program::SourceRange r) const {
    if (r.begin >= r.end || r.end > text_.size()) return "";
    return text_.substr(r.begin, r.end - r.begin);
  }

  // The step as written, its first line only (a block's body follows on its own lines).
  std::string first_line(program::SourceRange r) const {
    std::string s = written(r);
    size_t nl = s.find_first_of("\r\n");
    return nl == std::string::npos ? s : s.substr(0, nl);
  }

  // The break conditions and branches that watch over a body (a task's or a block's), as
  // written: what unbreak and unbranch take.
  void watches(const program::Block& b, json& out) const {
    out["breaks"] = json::array();
    for (const program::Guard& g : b.breaks) out["breaks"].push_back(written(g.where));
    out["branches"] = json::array();
    for (const program::Branch& br : b.branches)
      out["branches"].push_back({{"guard", written(br.when.where)}, {"handler", br.then ? first_line(br.then->where) : ""}});
  }

  static void atoms_of(const program::Guard& g, std::vector<const program::Guard*>& out) {
    if (g.kind == program::Guard::Kind::Atom) out.push_back(&g);
    for (const program::Guard& o : g.operands) atoms_of(o, out);
  }

  static const char* kind_name(program::Step::Kind k) {
    switch (k) {
      case program::Step::Kind::Motor: return "motor";
      case program::Step::Kind::Achieve: return "achieve";
      case program::Step::Kind::Command: return "command";
      case program::Step::Kind::Call: return "call";
      case program::Step::Kind::Block: return "block";
    }
    return "step";
  }

  // Every step of `b`, depth first, each with its path ("3", "3.2") as edits address it.
  void block(const program::Block& b, const std::string& prefix, json& out) const {
    for (size_t i = 0; i < b.steps.size(); ++i) {
      const program::Step& s = b.steps[i];
      std::string path = prefix + std::to_string(i + 1);
      json step = {{"path", path}, {"kind", kind_name(s.kind)}, {"text", first_line(s.where)},
                   {"begin", s.where.begin}, {"end", s.where.end}};
      step.update(place(s.where.begin));
      if (s.kind == program::Step::Kind::Motor) step["motor"] = std::string(program::motor_state_name(s.motor));
      if (s.kind == program::Step::Kind::Command || s.kind == program::Step::Kind::Call) step["name"] = s.name;
      std::vector<const program::Guard*> atoms;
      if (s.until) atoms_of(*s.until, atoms);
      if (s.kind == program::Step::Kind::Achieve) atoms_of(s.goal, atoms);
      step["guard"] = json::array();
      json sentences = json::object();  // each atom's sentence, by the atom as written
      auto said = [&](const program::Guard& g) {
        if (std::string sentence = say_(g); !sentence.empty()) sentences[written(g.where)] = sentence;
        return written(g.where);
      };
      for (const program::Guard* a : atoms) step["guard"].push_back(said(*a));
      if (s.provenance) {
        const program::Provenance& p = *s.provenance;
        step["guessed"] = p.guessed;
        if (p.has_pose) step["pose"] = pose_json(p.x, p.y, p.yaw);
        step["seen"] = json::array();
        for (const program::Guard& g : p.seen) step["seen"].push_back(said(g));
      }
      step["sentences"] = sentences;
      if (s.block) {
        step["block"] = s.block->kind == program::Block::Kind::Loop ? "loop"
                        : s.block->kind == program::Block::Kind::Or ? "or" : "sequence";
        watches(*s.block, step);
      }
      out.push_back(step);
      if (s.block) block(*s.block, path + ".", out);
    }
  }

  syntax::SourceText source_;
  const std::string& text_;
  Say say_;
};

// The atom's sentence from its model ("moved 1.45 m"); "" for one with a parameter (its
// value is known only when the task runs) or a model that gives none.
std::string sentence_of(perception::Perception& perception, const program::Guard& g) {
  perception::Atom atom{g.predicate, {}};
  for (const program::Value& v : g.args) {
    if (v.kind == program::Value::Kind::Param) return "";
    atom.args.push_back(v.kind == program::Value::Kind::Number ? perception::Arg::of(v.number)
                        : v.kind == program::Value::Kind::Any  ? perception::Arg::any()
                                                               : perception::Arg::of(v.text));
  }
  return perception.describe(atom);
}

}  // namespace

Reply Session::replace_text(const std::string& text) {
  if (text == impl_->text) return check();
  impl_->stop_playback();
  syntax::TextChange change = change_between(impl_->text, text);
  impl_->undos.push_back({change.inverse(), "the text edit at byte " + std::to_string(change.offset)});
  impl_->text = text;
  impl_->recheck();
  return check();
}

Reply Session::edit_json(const std::string& json_text) {
  program::EditFromJson parsed = program::edit_from_json(json_text);
  if (!parsed.edit) return failure(parsed.error);
  return impl_->apply(*parsed.edit);
}

uint64_t Session::version() const { return impl_->version; }

std::string Session::document_json() const {
  const Impl& s = *impl_;
  perception::Perception& perception = impl_->perception;
  DocumentWriter w(s.path.empty() ? "session" : s.path, s.text,
                   [&perception](const program::Guard& g) { return sentence_of(perception, g); });
  json out = {{"version", s.version}, {"path", s.path}, {"ok", s.checked->ok() && !s.text.empty()},
              {"undo", !s.undos.empty()}};
  out["diagnostics"] = json::array();
  for (const syntax::Diagnostic& d : s.checked->diagnostics) out["diagnostics"].push_back(w.diagnostic(d));
  out["tasks"] = json::array();
  for (const program::Task& t : s.checked->program.tasks) out["tasks"].push_back(w.task(t));
  return out.dump();
}

namespace {

// How far the footprint reaches from the robot's centre on each side: where the side
// predicates (clear, adjacent, obstacle) start measuring, as the models' ctx.robot.reach.
json reach_json(const robot::RobotDescription& r) {
  double front = 0, back = 0, left = 0, right = 0;
  for (robot::Point2D p : r.footprint) {
    front = std::max(front, p.x), back = std::max(back, -p.x);
    left = std::max(left, p.y), right = std::max(right, -p.y);
  }
  auto mm = [](double v) { return std::round(v * 1000) / 1000; };
  return {{"front", mm(front)}, {"back", mm(back)}, {"left", mm(left)}, {"right", mm(right)}};
}

json predicate_json(const program::PredicateSignature& p, const perception::ModelInfo* model) {
  json args = json::array();
  for (const program::ArgSpec& a : p.args) {
    json symbols = json::array();
    for (std::string_view s : program::symbols_of(a.kind)) symbols.push_back(std::string(s));
    args.push_back({{"name", a.name}, {"kind", std::string(program::arg_kind_name(a.kind))},
                    {"numeric", program::is_numeric(a.kind)}, {"symbols", symbols}});
  }
  json params = json::object();
  if (model)
    for (const auto& [name, value] : model->params) params[name] = value;
  return {{"name", p.name}, {"args", args}, {"achieve", p.achieve}, {"summary", p.summary}, {"params", params}};
}

}  // namespace

std::string Session::predicates_json() const {
  const Impl& s = *impl_;
  json out = {{"predicates", json::array()}};
  for (const program::PredicateSignature& p : s.catalog.all())
    out["predicates"].push_back(predicate_json(p, s.perception.find(p.name)));
  const robot::RobotDescription& r = *s.context.robot;
  out["robot"] = {{"reach", reach_json(r)}};
  for (const robot::SensorDescription& d : r.sensors)
    if (d.kind == robot::SensorDescription::Kind::Fiducial) {
      out["robot"]["fiducial"] = {{"range", d.range_max}, {"fov", d.fov}};
      break;
    }
  return out.dump();
}

std::string Session::world_json() const {
  static const world::World kNone;  // a ROS robot with no --world: nothing to draw but the robot
  const world::World& w = impl_->backend->world() ? *impl_->backend->world() : kNone;
  const world::OccupancyGrid& g = w.grid;
  json runs = json::array();  // [row, first column, length]: row 0 at the bottom
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width();) {
      if (!g.occupied(x, y)) { ++x; continue; }
      int from = x;
      while (x < g.width() && g.occupied(x, y)) ++x;
      runs.push_back({y, from, x - from});
    }
  json out = {{"name", w.name},
              {"grid", {{"width", g.width()}, {"height", g.height()}, {"resolution", g.resolution()},
                        {"origin", {g.origin_x(), g.origin_y()}}, {"runs", runs}}}};
  out["objects"] = json::array();
  for (size_t i = 0; i < w.objects.size(); ++i) {
    const world::WorldObject& o = w.objects[i];
    json shapes = json::array();
    for (const auto& shape : o.shapes) shapes.push_back(points_json(shape));  // in the object's frame
    robot::Pose2D p = impl_->backend->object_pose(i);
    out["objects"].push_back({{"name", o.name}, {"color", o.color}, {"shapes", shapes},
                              {"pose", pose_json(p.x, p.y, p.yaw)}, {"moving", o.motion.has_value()},
                              {"fiducial", o.fiducial_return}, {"obstacle", o.obstacle_return}});
  }
  const robot::RobotDescription& r = impl_->backend->description();
  std::string color = impl_->backend->simulator() && !w.robots.empty() ? w.robots.front().color : "gray";
  out["robot"] = {{"name", r.name}, {"color", color}, {"footprint", points_json(r.footprint)}, {"radius", r.radius}};
  return out.dump();
}

std::string Session::robot_json(bool laser) const {
  const Impl& s = *impl_;
  robot::Pose2D p = pose();
  json out = {{"time", std::round(time() * 1000) / 1000}, {"pose", pose_json(p.x, p.y, p.yaw)},
              {"running", running()}, {"task", running_task()}, {"version", s.version}};
  out["where"] = s.playback ? json(s.playback->where()) : json::array();
  out["demonstrating"] = s.demo != nullptr;
  if (s.demo) out["waypoints"] = waypoints_json(s.demo->driver->waypoints_ahead());
  // The planned trajectory: the corners still to go of the goto under way.
  out["plan"] = points_json(s.demo ? s.demo->driver->path_ahead()
                            : s.playback ? s.playback->path_ahead() : std::vector<robot::Point2D>{});
  json moving = json::array();
  const world::World* w = s.backend->world();
  for (size_t i = 0; w && i < w->objects.size(); ++i)
    if (w->objects[i].motion) {
      robot::Pose2D o = s.backend->object_pose(i);
      moving.push_back({{"index", i}, {"pose", pose_json(o.x, o.y, o.yaw)}});
    }
  out["objects"] = moving;
  if (laser) {
    std::vector<robot::Point2D> hits;
    robot::SensorFrame f = s.backend->frame();
    for (const robot::RangeScan& scan : f.scans) {
      if (scan.sensor.rfind("sonar", 0) == 0) continue;
      robot::Point2D from = to_world(p, {scan.mount.x, scan.mount.y});
      for (size_t k = 0; k < scan.ranges.size(); ++k) {
        double a = p.yaw + scan.mount.yaw + scan.angle_min + static_cast<double>(k) * scan.angle_increment;
        hits.push_back({from.x + scan.ranges[k] * std::cos(a), from.y + scan.ranges[k] * std::sin(a)});
      }
    }
    out["laser"] = points_json(hits);
  }
  return out.dump();
}

std::string Session::transitions_json(const std::string& task) const {
  Transitions found = transitions(task);
  json list = json::array();
  for (const TransitionView& t : found.list)
    list.push_back({{"number", t.number}, {"pose", pose_json(t.pose.x, t.pose.y, t.pose.yaw)},
                    {"time", std::round(t.time * 1000) / 1000},
                    {"from", t.from}, {"to", t.to}, {"step", t.step ? json(*t.step) : json(nullptr)},
                    {"step_text", t.step_text}, {"why", t.why}, {"observed", t.observed}});
  return json{{"ok", found.reply.ok}, {"message", found.reply.text}, {"transitions", list}}.dump();
}

std::string Session::overhead_png(std::string& error) const {
  world::ViewOptions view;
  view.trails = {impl_->trail};
  const world::Simulator* sim = impl_->backend->simulator();
  if (!sim) return error = "no overhead view: the robot is " + impl_->backend->label() + ", not simulated", "";
  world::OverheadView drawn = world::render_overhead(*sim, view);
  std::optional<std::string> png =
      world::detail::encode_png_bgr(drawn.image.bgr.data(), drawn.image.width, drawn.image.height, error);
  return png ? *png : "";
}

}  // namespace spbd::session
