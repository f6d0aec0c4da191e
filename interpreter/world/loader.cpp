// The loader: a resolved Stage worldfile (or a ROS map) into a World the simulator runs.
#include "spbd/world/loader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <set>
#include <string_view>

#include "spbd/world/bitmap.h"
#include "spbd/world/ros_map.h"
#include "world/geometry.h"

namespace spbd::world {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Properties that only change how Stage draws or runs its GUI: skipped without a word.
bool is_gui_only(const std::string& name) {
  static const std::set<std::string> names = {
      "color", "color_rgba", "gui_nose", "gui_grid", "gui_move", "gui_outline", "gui_boundary", "trail_length",
      "trail_interval", "show_data", "scale", "center", "rotate", "size", "name", "pose", "origin", "fancy"};
  return names.count(name) > 0 || name.rfind("gui_", 0) == 0;
}

// Sections that configure Stage's windows and plugins, not the world.
bool is_section(const std::string& base) { return base == "window" || base == "gui_interface" || base == "plugin"; }

// Stage's unit_length and unit_angle (Worldfile::Load): the units lengths and angles are
// written in. Stage converts each where it reads it as one (ReadLength, ReadAngle, or a
// tuple's 'l' and 'a'); other numbers, the grid's `resolution` among them, are as written.
struct Units {
  double per_metre = 1;   // "m": 1, "cm": 100, "mm": 1000
  double radians = kDeg;  // in one unit of angle: "degrees": pi/180, "radians": 1
  double length(double written) const { return written / per_metre; }
  double angle(double written) const { return written * radians; }
};

struct UnitName {
  std::string_view name;
  double value;
};

class Builder {
 public:
  Builder(const Worldfile& file, WorldDiagnostics& ds) : file_(file), ds_(ds) {}

  World run() {
    world_.name = std::filesystem::path(file_.path).stem().string();
    read_units();
    if (auto* r = global("resolution")) resolution_ = positive(*r, resolution_);
    if (auto* t = global("interval_sim")) world_.step = positive(*t, 100) / 1000.0;
    if (auto* t = global("threads")) world_.threads = threads(*t);
    for (const WfProperty& g : file_.globals) note_global(g);
    for (const WfEntity& e : file_.models) add_top_level(e);
    build_grid();
    return std::move(world_);
  }

 private:
  // ---- properties ----
  const WfProperty* global(const char* name) { return file_.global(name); }

  double positive(const WfProperty& p, double fallback) {
    if (p.values.empty() || p.values[0].kind != WfValue::Kind::Number || !(p.values[0].number > 0)) {
      ds_.error(p.file, p.offset, "'" + p.name + "' must be a positive number");
      return fallback;
    }
    return p.values[0].number;
  }

  // Stage's `threads`: how many threads sense; below 1 is 1, with a warning, as in Stage.
  // More than kMaxThreads is surely a mistake (each is a thread started): that many.
  unsigned threads(const WfProperty& p) {
    constexpr unsigned kMaxThreads = 64;
    const WfValue* v = p.values.empty() ? nullptr : &p.values[0];
    if (!v || v->kind != WfValue::Kind::Number || v->number != std::floor(v->number)) {
      ds_.error(v ? v->file : p.file, v ? v->offset : p.offset, "'threads' must be a whole number");
      return 1;
    }
    if (v->number < 1) {
      ds_.warning(v->file, v->offset, "'threads' below 1 is 1, as in Stage");
      return 1;
    }
    if (v->number > kMaxThreads) {
      ds_.warning(v->file, v->offset, "'threads' is at most " + std::to_string(kMaxThreads) + "; " +
                                          std::to_string(kMaxThreads) + " are used");
      return kMaxThreads;
    }
    return static_cast<unsigned>(v->number);
  }

  void note_global(const WfProperty& g) {
    static const std::set<std::string> known = {"resolution", "interval_sim", "quit_time", "paused",
                                                "speedup", "threads", "interval_real", "show_clock",
                                                "show_clock_interval", "unit_length", "unit_angle"};
    if (!known.count(g.name)) unsupported(g);
  }

  // ---- units ----
  void read_units() {
    static constexpr UnitName lengths[] = {{"m", 1}, {"cm", 100}, {"mm", 1000}};
    static constexpr UnitName angles[] = {{"degrees", kDeg}, {"radians", 1}};
    if (auto* p = global("unit_length")) units_.per_metre = unit_named(*p, lengths, units_.per_metre);
    if (auto* p = global("unit_angle")) units_.radians = unit_named(*p, angles, units_.radians);
  }

  // The unit a unit_* property names; another is an error (Stage would silently keep its
  // default), and the default stands.
  template <size_t N>
  double unit_named(const WfProperty& p, const UnitName (&known)[N], double fallback) {
    const WfValue* v = p.values.empty() ? nullptr : &p.values[0];
    std::string written = v ? v->text : "";
    std::string names;
    for (const UnitName& u : known) {
      if (written == u.name) return u.value;
      names += (names.empty() ? "\"" : ", \"") + std::string(u.name) + "\"";
    }
    ds_.error(v ? v->file : p.file, v ? v->offset : p.offset,
              "'" + p.name + "' takes one of " + names + "; '" + written + "' is not one");
    return fallback;
  }

  void unsupported(const WfProperty& p) {
    if (!reported_.insert({p.file, p.offset}).second) return;
    ds_.warning(p.file, p.offset, "spbd does not simulate '" + p.name + "'; it is skipped");
  }

  void unsupported_model(const WfEntity& e) {
    if (!reported_.insert({e.file, e.offset}).second) return;
    ds_.warning(e.file, e.offset, "spbd does not simulate '" + e.base() + "' models ('" + e.type + "'); it is skipped");
  }

  std::vector<double> numbers(const WfEntity& e, const char* name) {
    const WfProperty* p = e.find(name);
    std::vector<double> out;
    if (!p) return out;
    used_.insert(p);
    for (const WfValue& v : p->values) {
      if (v.kind != WfValue::Kind::Number) {
        ds_.error(v.file, v.offset, "'" + std::string(name) + "' takes numbers; '" + v.text + "' is not one");
        return {};
      }
      out.push_back(v.number);
    }
    return out;
  }

  double number(const WfEntity& e, const char* name, double fallback) {
    auto v = numbers(e, name);
    return v.empty() ? fallback : v[0];
  }

  // A length in metres (the fallback is one), as Stage's ReadLength reads it.
  double length(const WfEntity& e, const char* name, double metres) {
    auto v = numbers(e, name);
    return v.empty() ? metres : units_.length(v[0]);
  }

  // An angle in radians (the fallback is one), as Stage's ReadAngle reads it.
  double angle(const WfEntity& e, const char* name, double radians) {
    auto v = numbers(e, name);
    return v.empty() ? radians : units_.angle(v[0]);
  }

  // A tuple as Stage's ReadTuple reads it with a format: 'l' a length, 'a' an angle, any
  // other letter (and elements past the format) a plain number.
  std::vector<double> tuple(const WfEntity& e, const char* name, std::string_view format) {
    auto v = numbers(e, name);
    for (size_t i = 0; i < v.size() && i < format.size(); ++i)
      v[i] = format[i] == 'l' ? units_.length(v[i]) : format[i] == 'a' ? units_.angle(v[i]) : v[i];
    return v;
  }

  // A tuple of lengths only, however long.
  std::vector<double> lengths(const WfEntity& e, const char* name) {
    auto v = numbers(e, name);
    for (double& x : v) x = units_.length(x);
    return v;
  }

  std::string text(const WfEntity& e, const char* name, const std::string& fallback) {
    const WfProperty* p = e.find(name);
    if (!p || p->values.empty()) return fallback;
    used_.insert(p);
    return p->values[0].text;
  }

  // Stage poses are [x y z a] (older worlds: [x y a]).
  Pose2D pose_of(const WfEntity& e, const char* name = "pose") {
    auto v = numbers(e, name);
    if (v.size() < 2) return {};
    double yaw = v.size() >= 4 ? v[3] : v.size() == 3 ? v[2] : 0;
    return {units_.length(v[0]), units_.length(v[1]), units_.angle(yaw)};
  }

  Point2D size_of(const WfEntity& e, Point2D fallback) {
    auto v = tuple(e, "size", "lll");
    return v.size() >= 2 ? Point2D{v[0], v[1]} : fallback;
  }

  // ---- shapes ----
  // Stage fits a model's blocks, all together, into a box of its size centred on its
  // origin; a model without blocks is that box. A bitmap model's blocks are its dark
  // pixels'. The origin (Stage's body offset, [x y z a]) moves and turns them in the
  // model's frame, as Stage draws a model at its pose and then its origin.
  std::vector<std::vector<Point2D>> shapes_of(const WfEntity& e, Point2D size) {
    if (const WfProperty* b = e.find("bitmap")) {
      used_.insert(b);
      auto blocks = load_stage_bitmap_blocks(bitmap_path(*b), size.x, size.y, ds_);
      std::vector<std::vector<Point2D>> shapes;
      for (const Polygon& block : blocks.value_or(std::vector<Polygon>{})) {
        auto& shape = shapes.emplace_back();
        for (auto [x, y] : block) shape.push_back({x, y});
      }
      return on_origin(e, std::move(shapes));
    }
    std::vector<std::vector<Point2D>> blocks;
    for (const WfEntity& c : e.children)
      if (c.type == "block") blocks.push_back(block_points(c));
    blocks.erase(std::remove_if(blocks.begin(), blocks.end(), [](const auto& b) { return b.size() < 3; }), blocks.end());
    if (blocks.empty()) blocks.push_back({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
    double min_x = std::numeric_limits<double>::max(), min_y = min_x, max_x = -min_x, max_y = -min_x;
    for (const auto& b : blocks)
      for (Point2D p : b) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    double sx = max_x > min_x ? size.x / (max_x - min_x) : 1, sy = max_y > min_y ? size.y / (max_y - min_y) : 1;
    for (auto& b : blocks)
      for (Point2D& p : b) p = {(p.x - min_x) * sx - size.x / 2, (p.y - min_y) * sy - size.y / 2};
    return on_origin(e, std::move(blocks));
  }

  // Shapes centred on the body's own (0, 0) moved onto the model's origin.
  std::vector<std::vector<Point2D>> on_origin(const WfEntity& e, std::vector<std::vector<Point2D>> shapes) {
    Pose2D origin = pose_of(e, "origin");
    for (auto& shape : shapes)
      for (Point2D& p : shape) p = to_world(origin, p);
    return shapes;
  }

  // A bitmap's file, as Stage finds it: relative to the file that names it.
  static std::string bitmap_path(const WfProperty& b) {
    std::string name = b.values.empty() ? "" : b.values[0].text;
    return (std::filesystem::path(b.file).parent_path() / name).string();
  }

  std::vector<Point2D> block_points(const WfEntity& block) {
    int n = static_cast<int>(number(block, "points", 0));
    std::vector<Point2D> pts;
    for (int i = 0; i < n && i < 10000; ++i) {
      const WfProperty* p = block.find("point", i);
      if (!p || p->values.size() < 2) {
        ds_.error(block.file, block.offset, "block has 'points " + std::to_string(n) + "' but no point[" + std::to_string(i) + "]");
        return {};
      }
      used_.insert(p);
      pts.push_back({units_.length(p->values[0].number), units_.length(p->values[1].number)});
    }
    return pts;
  }

  // ---- models ----
  void add_top_level(const WfEntity& e) {
    if (is_section(e.base())) return;
    if (e.is_a("position")) return add_robot(e);
    if (e.find("bitmap") && is_floorplan(e)) return add_floorplan(e);
    if (e.base() == "model") return add_object(e);
    unsupported_model(e);
  }

  // A bitmap model is part of the static grid, the map, unless something about it needs
  // it to stay a thing of its own: it moves (waypoints; position models are robots) or
  // carries a fiducial. map.inc's `floorplan` (Stage 4) and `map` (older) always are.
  static bool is_floorplan(const WfEntity& e) {
    if (e.is_a("floorplan") || e.is_a("map")) return true;
    const WfProperty* f = e.find("fiducial_return");
    bool fiducial = f && !f->values.empty() && f->values[0].kind == WfValue::Kind::Number && f->values[0].number != 0;
    return !e.find("waypoints") && !fiducial;
  }

  // A floorplan's body is drawn at its pose and then its origin, as any model's. A Stage
  // image is scaled to the model's size there; a ROS map (.yaml) keeps its own scale and
  // placement (its resolution and origin) within the model's frame, so that the model's
  // pose and origin move and turn the whole map, and a `size` is ignored (a warning if it
  // disagrees with the map's own).
  void add_floorplan(const WfEntity& e) {
    const WfProperty* b = e.find("bitmap");
    used_.insert(b);
    std::string path = bitmap_path(*b);
    Pose2D pose = pose_of(e), origin = pose_of(e, "origin");
    Point2D centre = to_world(pose, {origin.x, origin.y});
    Pose2D body{centre.x, centre.y, pose.yaw + origin.yaw};
    if (path.size() > 5 && path.substr(path.size() - 5) == ".yaml") {
      if (auto m = load_ros_map(path, ds_)) {
        warn_if_size_ignored(e, m->grid);
        floorplans_.push_back({std::move(m->grid), body});
      }
    } else {
      Point2D size = size_of(e, {0, 0});
      BitmapPlacement placed{size.x, size.y, body.x, body.y, body.yaw};
      auto g = load_stage_bitmap(path, placed, resolution_, number(e, "boundary", 0) != 0, ds_);
      if (g) floorplans_.push_back({std::move(*g), Pose2D{0, 0, 0}});
    }
    report_leftovers(e);
  }

  void warn_if_size_ignored(const WfEntity& e, const OccupancyGrid& map) {
    const WfProperty* p = e.find("size");
    if (!p) return;
    Point2D size = size_of(e, {0, 0});
    double w = map.width() * map.resolution(), h = map.height() * map.resolution();
    if (std::abs(size.x - w) <= map.resolution() && std::abs(size.y - h) <= map.resolution()) return;
    char extent[64];
    std::snprintf(extent, sizeof extent, "%g x %g m", w, h);
    ds_.warning(p->file, p->offset,
                "a ROS map keeps its own resolution and origin (this one is " + std::string(extent) + "); 'size' is ignored");
  }

  void add_object(const WfEntity& e) {
    WorldObject o;
    o.name = text(e, "name", e.type + ":" + std::to_string(world_.objects.size()));
    o.pose = pose_of(e);
    o.shapes = shapes_of(e, size_of(e, {0.1, 0.1}));  // Stage's default model size
    o.fiducial_return = static_cast<int>(number(e, "fiducial_return", 0));
    o.obstacle_return = number(e, "obstacle_return", 1) != 0;
    o.ranger_return = number(e, "ranger_return", number(e, "laser_return", 1)) > 0;
    o.color = text(e, "color", "black");
    o.motion = motion_of(e);
    world_.objects.push_back(std::move(o));
    report_leftovers(e);
  }

  // spbd's extension: waypoints [x0 y0 x1 y1 ...], speed (lengths a second), repeat 1|0,
  // start_after (seconds of simulated time it waits where it stands before it walks).
  std::optional<Motion> motion_of(const WfEntity& e) {
    auto w = lengths(e, "waypoints");
    if (w.empty()) return std::nullopt;
    Motion m;
    if (w.size() % 2) ds_.error(e.find("waypoints")->file, e.find("waypoints")->offset, "waypoints come in x y pairs");
    for (size_t i = 0; i + 1 < w.size(); i += 2) m.waypoints.push_back({w[i], w[i + 1]});
    m.speed = length(e, "speed", 0.3);
    m.repeat = number(e, "repeat", 1) != 0;
    m.start_after = number(e, "start_after", 0);
    if (const WfProperty* p = e.find("start_after"); p && !(m.start_after >= 0 && std::isfinite(m.start_after))) {
      ds_.error(p->file, p->offset, "'start_after' is the seconds an object waits before it moves: 0 or more");
      m.start_after = 0;
    }
    return m;
  }

  // spbd's extension: motor_speeds [forward backward turn] (lengths and an angle a
  // second), the speeds of a demonstration's motor states; warned if beyond the limits.
  std::optional<robot::MotorSpeeds> motor_speeds_of(const WfEntity& e, const robot::MotionLimits& lim) {
    const WfProperty* p = e.find("motor_speeds");
    if (!p) return std::nullopt;
    auto v = tuple(e, "motor_speeds", "lla");
    if (v.size() != 3 || !(v[0] > 0 && v[1] > 0 && v[2] > 0) || !std::isfinite(v[0] + v[1] + v[2])) {
      if (v.size() == p->values.size())  // not already an error about a value that is no number
        ds_.error(p->file, p->offset, "'motor_speeds' takes [forward backward turn], each above 0");
      return std::nullopt;
    }
    robot::MotorSpeeds m{v[0], v[1], v[2]};
    if (m.forward > lim.max_linear || m.backward > lim.max_linear || m.turn > lim.max_angular) {
      char bounds[96];
      std::snprintf(bounds, sizeof bounds, "%g m/s and %g degrees/s", lim.max_linear, lim.max_angular / kDeg);
      ds_.warning(p->file, p->offset,
                  "'motor_speeds' exceeds the robot's velocity bounds (" + std::string(bounds) +
                      "); the robot will drive no faster than those");
    }
    return m;
  }

  void add_robot(const WfEntity& e) {
    RobotSpec r;
    robot::RobotDescription& d = r.description;
    d.name = text(e, "name", "robot" + std::to_string(world_.robots.size()));
    r.start = pose_of(e);
    auto shapes = shapes_of(e, size_of(e, {0.44, 0.38}));
    d.footprint = hull_box(shapes);
    for (Point2D p : d.footprint) d.radius = std::max(d.radius, std::hypot(p.x, p.y));
    read_limits(e, d.limits);
    d.motor_speeds = motor_speeds_of(e, d.limits);
    std::string drive = text(e, "drive", "diff");
    if (drive != "diff") ds_.warning(e.find("drive")->file, e.find("drive")->offset, "spbd drives '" + drive + "' robots as differential drive");
    r.ground_truth = text(e, "localization", "gps") == "gps";
    if (auto v = numbers(e, "odom_error"); v.size() >= 4) r.odometry_error = {v[0], v[1], v[3]};
    r.fiducial_return = static_cast<int>(number(e, "fiducial_return", 0));
    r.color = text(e, "color", "red");
    for (const WfEntity& c : e.children) add_sensor(c, {0, 0, 0}, d);
    world_.robots.push_back(std::move(r));
    report_leftovers(e);
  }

  // The footprint as one convex box around the blocks (enough for collisions).
  static std::vector<Point2D> hull_box(const std::vector<std::vector<Point2D>>& shapes) {
    double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
    for (const auto& s : shapes)
      for (Point2D p : s) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    return {{max_x, min_y}, {max_x, max_y}, {min_x, max_y}, {min_x, min_y}};
  }

  // velocity_bounds / acceleration_bounds [xmin xmax ymin ymax zmin zmax amin amax].
  void read_limits(const WfEntity& e, robot::MotionLimits& lim) {
    auto largest = [](const std::vector<double>& v, size_t i) { return std::max(std::abs(v[i]), std::abs(v[i + 1])); };
    if (auto v = tuple(e, "velocity_bounds", "llllllaa"); v.size() >= 8)
      lim.max_linear = largest(v, 0), lim.max_angular = largest(v, 6);
    if (auto v = tuple(e, "acceleration_bounds", "llllllaa"); v.size() >= 8)
      lim.max_linear_accel = largest(v, 0), lim.max_angular_accel = largest(v, 6);
  }

  void add_sensor(const WfEntity& c, Pose2D parent, robot::RobotDescription& d) {
    Pose2D at = compose(parent, pose_of(c));
    using K = robot::SensorDescription::Kind;
    if (c.type == "block") return;
    if (c.base() == "ranger" || c.base() == "laser") {
      bool any = false;
      for (const WfEntity& s : c.children)
        if (s.base() == "sensor") add_range_sensor(s, at, d), any = true;
      if (!any && c.base() == "laser") add_range_sensor(c, parent, d);
      return;
    }
    if (c.base() == "fiducial") {
      // Stage's defaults: ids read within 5 m, fiducials seen within 8 m, over 180 degrees.
      robot::SensorDescription s{K::Fiducial, "fiducial", at, length(c, "range_min", 0), length(c, "range_max", 8),
                                 angle(c, "fov", 180 * kDeg), 0, length(c, "range_max_id", 5)};
      d.sensors.push_back(s);
      return;
    }
    unsupported_model(c);
  }

  void add_range_sensor(const WfEntity& s, Pose2D at, robot::RobotDescription& d) {
    using K = robot::SensorDescription::Kind;
    Pose2D mount = compose(at, pose_of(s));
    double range_min = 0, range_max = 8, fov = angle(s, "fov", 180 * kDeg);
    if (auto r = tuple(s, "range", "ll"); r.size() >= 2) range_min = r[0], range_max = r[1];
    if (auto v = tuple(s, "view", "lla"); v.size() >= 3) range_min = v[0], range_max = v[1], fov = v[2];  // older sonars
    range_max = length(s, "range_max", range_max);
    int samples = static_cast<int>(number(s, "samples", 1));
    K kind = samples > 1 ? K::Laser : K::Sonar;
    int n = 0;
    for (const auto& x : d.sensors) n += x.kind == kind;
    std::string name = kind == K::Laser ? (n ? "laser:" + std::to_string(n) : "laser") : "sonar:" + std::to_string(n);
    d.sensors.push_back({kind, name, mount, range_min, range_max, fov, samples});
    // Stage 4's noise [range_const range_prop angular]; absent: none.
    if (auto v = tuple(s, "noise", "lfa"); !v.empty())
      d.sensors.back().noise = {v[0], v.size() > 1 ? v[1] : 0, v.size() > 2 ? v[2] : 0};
  }

  void report_leftovers(const WfEntity& e) {
    static const std::set<std::string> used_by_name = {"range_max_id", "waypoints", "speed", "repeat", "start_after",
                                                       "boundary", "drive", "localization", "motor_speeds",
                                                       "localization_origin", "odom_error", "velocity_bounds",
                                                       "acceleration_bounds", "fiducial_return", "obstacle_return",
                                                       "ranger_return", "laser_return"};
    for (const WfProperty& p : e.properties)
      if (!used_.count(&p) && !is_gui_only(p.name) && !used_by_name.count(p.name)) unsupported(p);
  }

  // ---- the grid ----
  // The grid covers the floorplans, or (without any) every object and robot with a
  // margin, so that rays and the overhead view reach the whole world.
  void build_grid() {
    double min_x = std::numeric_limits<double>::max(), min_y = min_x, max_x = -min_x, max_y = -min_x;
    auto cover = [&](double x0, double y0, double x1, double y1) {
      min_x = std::min(min_x, x0), min_y = std::min(min_y, y0), max_x = std::max(max_x, x1), max_y = std::max(max_y, y1);
    };
    for (const auto& [g, at] : floorplans_) {
      double x0 = g.origin_x(), y0 = g.origin_y(), x1 = x0 + g.width() * g.resolution(), y1 = y0 + g.height() * g.resolution();
      for (Point2D corner : {Point2D{x0, y0}, Point2D{x1, y0}, Point2D{x1, y1}, Point2D{x0, y1}}) {
        Point2D p = to_world(at, corner);
        cover(p.x, p.y, p.x, p.y);
      }
    }
    if (floorplans_.empty()) {
      constexpr double kMargin = 1.0;
      for (const auto& o : world_.objects)
        for (const auto& shape : o.shapes)
          for (Point2D p : shape) {
            Pose2D at = compose(o.pose, {p.x, p.y, 0});
            cover(at.x - kMargin, at.y - kMargin, at.x + kMargin, at.y + kMargin);
          }
      for (const auto& r : world_.robots) cover(r.start.x - kMargin, r.start.y - kMargin, r.start.x + kMargin, r.start.y + kMargin);
      if (min_x > max_x) cover(-10, -10, 10, 10);
    }
    int w = static_cast<int>(std::ceil((max_x - min_x) / resolution_)), h = static_cast<int>(std::ceil((max_y - min_y) / resolution_));
    world_.grid = OccupancyGrid(w, h, resolution_, min_x, min_y);
    for (const auto& [g, at] : floorplans_) {
      bool placed = at.x == 0 && at.y == 0 && at.yaw == 0 && g.resolution() == resolution_;
      if (placed) copy_cells(g);
      else draw_cells(g, at);
    }
  }

  // A grid already on the world's lattice: cell by cell.
  void copy_cells(const OccupancyGrid& g) {
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x)
        if (g.occupied(x, y))
          world_.grid.set_occupied(world_.grid.cell_x(g.origin_x() + (x + 0.5) * g.resolution()),
                                   world_.grid.cell_y(g.origin_y() + (y + 0.5) * g.resolution()), true);
  }

  // A grid of another resolution, or moved and turned: each run of occupied cells in a
  // row is a rectangle, and every world cell it overlaps is occupied.
  void draw_cells(const OccupancyGrid& g, const Pose2D& at) {
    double r = g.resolution();
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        if (!g.occupied(x, y)) continue;
        int start = x;
        while (x + 1 < g.width() && g.occupied(x + 1, y)) ++x;
        double x0 = g.origin_x() + start * r, x1 = g.origin_x() + (x + 1) * r;
        double y0 = g.origin_y() + y * r, y1 = y0 + r;
        Polygon run;
        for (Point2D corner : {Point2D{x0, y0}, Point2D{x1, y0}, Point2D{x1, y1}, Point2D{x0, y1}}) {
          Point2D p = to_world(at, corner);
          run.emplace_back(p.x, p.y);
        }
        rasterise_polygon(world_.grid, run);
      }
  }

  const Worldfile& file_;
  WorldDiagnostics& ds_;
  World world_;
  Units units_;
  double resolution_ = 0.02;  // Stage's default
  // Each floorplan's grid and where its frame lies in the world (Stage images are placed
  // already; a ROS map lies in its model's frame).
  struct Floorplan {
    OccupancyGrid grid;
    Pose2D at;
  };
  std::vector<Floorplan> floorplans_;
  std::set<const WfProperty*> used_;
  std::set<std::pair<std::string, uint32_t>> reported_;
};

}  // namespace

World build_world(const Worldfile& file, WorldDiagnostics& diagnostics) { return Builder(file, diagnostics).run(); }

std::optional<World> load_world(const std::string& path, const LoadOptions& options, WorldDiagnostics& ds) {
  bool yaml = path.size() > 5 && path.substr(path.size() - 5) == ".yaml";
  if (!yaml) {
    Worldfile f = read_worldfile(path, ds);
    if (ds.has_errors()) return std::nullopt;
    World w = build_world(f, ds);
    if (ds.has_errors()) return std::nullopt;
    return w;
  }
  auto map = load_ros_map(path, ds);
  if (!map) return std::nullopt;
  World w;
  w.name = std::filesystem::path(path).stem().string();
  w.grid = std::move(map->grid);
  RobotSpec r;
  r.description = pioneer3dx(options.robot_name);
  r.start = options.start.value_or(Pose2D{0, 0, 0});
  w.robots.push_back(std::move(r));
  return w;
}

}  // namespace spbd::world
