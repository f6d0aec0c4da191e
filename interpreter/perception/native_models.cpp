// The native twins. Each function mirrors its Lua model in stdlib/models/ (named in its
// comment) expression for expression: change one, change the other.
#include "perception/native_models.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace spbd::perception {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHuge = std::numeric_limits<double>::infinity();
constexpr std::array<Side, 4> kSides = {kFront, kBack, kLeft, kRight};
constexpr std::array<std::string_view, 4> kSideNames = {"front", "back", "left", "right"};

// wrap() of _common.lua.
double wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a = a + 2 * kPi;
  return a - kPi;
}

Arg word(std::string_view w) { return Arg::of(std::string(w)); }
bool is_any(const Arg& a) { return a.kind == Arg::Kind::Any; }

double param(const std::map<std::string, double>& params, const char* name) {
  auto it = params.find(name);
  return it == params.end() ? 0 : it->second;
}

// Calls `holds` for the side an argument names, or for each side when it is '_':
// on_side() of _common.lua.
template <typename F>
bool on_side(const Arg& arg, F holds) {
  if (!is_any(arg)) return holds(*side_named(arg.word));
  for (Side s : kSides)
    if (holds(s)) return true;
  return false;
}

// --- at.lua -------------------------------------------------------------------------
class At : public NativeModel {
  double tolerance_ = 0;

 public:
  void configure(const std::map<std::string, double>& p) override { tolerance_ = param(p, "tolerance"); }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    double dx = s.pose.x - args[0].number, dy = s.pose.y - args[1].number;
    return dx * dx + dy * dy <= tolerance_ * tolerance_;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    out.push_back({Arg::of(s.pose.x), Arg::of(s.pose.y)});
  }
};

// --- orientation.lua ----------------------------------------------------------------
class Orientation : public NativeModel {
  double tolerance_ = 0;

 public:
  void configure(const std::map<std::string, double>& p) override { tolerance_ = param(p, "tolerance"); }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    return std::abs(wrap(s.pose.yaw - args[0].number)) <= tolerance_;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    out.push_back({Arg::of(wrap(s.pose.yaw))});
  }
};

// --- movedBy.lua --------------------------------------------------------------------
class MovedBy : public NativeModel {
  double tolerance_ = 0;
  static double moved(const Scene& s) {
    const robot::Pose2D& start = s.context.origin.start();
    double dx = s.pose.x - start.x, dy = s.pose.y - start.y;
    return std::sqrt(dx * dx + dy * dy);
  }

 public:
  void configure(const std::map<std::string, double>& p) override { tolerance_ = param(p, "tolerance"); }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    return moved(s) >= std::abs(args[0].number) - tolerance_;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override { out.push_back({Arg::of(moved(s))}); }
};

// --- turnedBy.lua -------------------------------------------------------------------
class TurnedBy : public NativeModel {
  double tolerance_ = 0;

 public:
  void configure(const std::map<std::string, double>& p) override { tolerance_ = param(p, "tolerance"); }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    return std::abs(s.context.origin.turned()) >= std::abs(args[0].number) - tolerance_;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    out.push_back({Arg::of(std::abs(s.context.origin.turned()))});
  }
};

// The first object with this fiducial id (object_name() and objects_named() of _common.lua).
const WorldObject* object_with_id(const Context& ctx, int id) {
  for (const WorldObject& o : ctx.objects)
    if (o.fiducial_id == id) return &o;
  return nullptr;
}

const WorldObject* object_named(const Context& ctx, std::string_view name) {
  for (const WorldObject& o : ctx.objects)
    if (o.name == name) return &o;
  return nullptr;
}

// object_name() of _common.lua: an observation names the object, else gives the id.
Arg object_arg(const Context& ctx, int id) {
  const WorldObject* o = id != 0 ? object_with_id(ctx, id) : nullptr;
  return o ? word(o->name) : Arg::of(static_cast<double>(id));
}

// --- objectSpotted.lua --------------------------------------------------------------
class ObjectSpotted : public NativeModel {
  double center_ = 0;
  std::string_view bearing_name(double bearing) const {
    if (bearing > center_) return "left";
    if (bearing < -center_) return "right";
    return "center";
  }
  // The fiducial id the argument names (0: none can match): the `ids` of the Lua model.
  static int id_named(const Arg& what, const Context& ctx) {
    if (what.kind == Arg::Kind::Number) {
      int id = static_cast<int>(what.number);
      const WorldObject* o = object_with_id(ctx, id);
      return o ? o->fiducial_id : id;
    }
    const WorldObject* o = object_named(ctx, what.word);
    return o ? o->fiducial_id : 0;
  }

 public:
  void configure(const std::map<std::string, double>& p) override { center_ = param(p, "center"); }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    const Arg &what = args[0], &where = args[1];
    int id = is_any(what) ? 0 : id_named(what, s.context);
    for (const robot::FiducialDetection& f : s.frame.fiducials) {
      bool who = is_any(what) || (id != 0 && f.id == id);
      if (who && (is_any(where) || where.word == bearing_name(f.bearing))) return true;
    }
    return false;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    for (const robot::FiducialDetection& f : s.frame.fiducials)
      out.push_back({object_arg(s.context, f.id), word(bearing_name(f.bearing))});
  }
};

// --- adjacent.lua -------------------------------------------------------------------
class Adjacent : public NativeModel {
  double distance_ = 0, sector_ = 0;
  bool holds(Scene& s, Side side) const { return s.bumper(side) || s.clearance(side, sector_) <= distance_; }

 public:
  void configure(const std::map<std::string, double>& p) override {
    distance_ = param(p, "distance");
    sector_ = param(p, "sector");
  }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    return on_side(args[0], [&](Side side) { return holds(s, side); });
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    for (Side side : kSides)
      if (holds(s, side)) out.push_back({word(kSideNames[side])});
  }
};

// --- clear.lua ----------------------------------------------------------------------
class Clear : public NativeModel {
  double distance_ = 0, sector_ = 0;
  bool free(Scene& s, Side side) const { return !s.bumper(side) && s.clearance(side, sector_) > distance_; }

 public:
  void configure(const std::map<std::string, double>& p) override {
    distance_ = param(p, "distance");
    sector_ = param(p, "sector");
  }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    if (!is_any(args[0])) return free(s, *side_named(args[0].word));
    for (Side side : kSides)
      if (!free(s, side)) return false;
    return true;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    for (Side side : kSides)
      if (free(s, side)) out.push_back({word(kSideNames[side])});
  }
};

// --- obstacle.lua -------------------------------------------------------------------
class Obstacle : public NativeModel {
  double near_ = 0, far_ = 0, sector_ = 0;
  // obstacle_band(): "near", "far" or none.
  std::string_view band(Scene& s, Side side) const {
    double distance = s.clearance(side, sector_);
    if (distance <= near_) return "near";
    if (distance <= far_) return "far";
    return {};
  }

 public:
  void configure(const std::map<std::string, double>& p) override {
    near_ = param(p, "near");
    far_ = param(p, "far");
    sector_ = param(p, "sector");
  }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    const Arg& how = args[1];
    return on_side(args[0], [&](Side side) {
      std::string_view b = band(s, side);
      return !b.empty() && (is_any(how) || how.word == b);
    });
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    for (Side side : kSides) {
      std::string_view b = band(s, side);
      if (!b.empty()) out.push_back({word(kSideNames[side]), word(b)});
    }
  }
};

// --- near.lua -----------------------------------------------------------------------
// A thing near() may name: the robot (ROBOT), a world object, or a fiducial id alone.
struct Thing {
  bool robot = false;
  const WorldObject* object = nullptr;
  int id = 0;
  bool operator==(const Thing&) const = default;
};

class Near : public NativeModel {
  double min_ = 0, max_ = 0;

  // things_named()
  static std::vector<Thing> things_named(const Arg& what, const Scene& s) {
    const Context& ctx = s.context;
    if (what.kind == Arg::Kind::Word && what.word == "robot") return {Thing{true, nullptr, 0}};
    if (what.kind == Arg::Kind::Number) {
      int id = static_cast<int>(what.number);
      const WorldObject* o = object_with_id(ctx, id);
      return {o ? Thing{false, o, o->fiducial_id} : Thing{false, nullptr, id}};
    }
    if (what.kind == Arg::Kind::Word) {
      const WorldObject* o = object_named(ctx, what.word);
      return {Thing{false, o, o ? o->fiducial_id : 0}};
    }
    std::vector<Thing> things;
    for (const WorldObject& o : ctx.objects) things.push_back({false, &o, o.fiducial_id});
    for (const robot::FiducialDetection& f : s.frame.fiducials)
      if (f.id != 0 && !object_with_id(ctx, f.id)) things.push_back({false, nullptr, f.id});
    return things;
  }
  static const robot::FiducialDetection* seen(const Thing& t, const Scene& s) {
    if (t.id == 0) return nullptr;
    for (const robot::FiducialDetection& f : s.frame.fiducials)
      if (f.id == t.id) return &f;
    return nullptr;
  }
  // place_of()
  static std::optional<robot::Point2D> place_of(const Thing& t, const Scene& s) {
    if (t.robot) return robot::Point2D{s.pose.x, s.pose.y};
    if (const robot::FiducialDetection* f = seen(t, s)) {
      double a = s.pose.yaw + f->bearing;
      return robot::Point2D{s.pose.x + f->range * std::cos(a), s.pose.y + f->range * std::sin(a)};
    }
    if (t.object && t.object->where) return t.object->where;
    return std::nullopt;
  }
  // distance_between()
  static std::optional<double> distance_between(const Thing& a, const Thing& b, const Scene& s) {
    if (a.robot || b.robot) {
      const Thing& o = a.robot ? b : a;
      if (const robot::FiducialDetection* f = seen(o, s)) return f->range;
    }
    auto pa = place_of(a, s), pb = place_of(b, s);
    if (!pa || !pb) return std::nullopt;
    double dx = pa->x - pb->x, dy = pa->y - pb->y;
    return std::sqrt(dx * dx + dy * dy);
  }
  bool within(std::optional<double> d) const { return d && *d >= min_ && *d <= max_; }

 public:
  void configure(const std::map<std::string, double>& p) override {
    min_ = param(p, "min");
    max_ = param(p, "max");
  }
  bool test(const std::vector<Arg>& args, Scene& s) const override {
    for (const Thing& a : things_named(args[0], s))
      for (const Thing& b : things_named(args[1], s))
        if (within(distance_between(a, b, s)) && !(a == b)) return true;
    return false;
  }
  void observe(Scene& s, std::vector<std::vector<Arg>>& out) const override {
    Thing robot{true, nullptr, 0};
    for (const Thing& o : things_named(Arg::any(), s))
      if (within(distance_between(robot, o, s)))
        out.push_back({word("robot"), o.object ? word(o.object->name) : Arg::of(static_cast<double>(o.id))});
  }
};

}  // namespace

std::optional<Side> side_named(std::string_view w) {
  for (Side s : kSides)
    if (kSideNames[s] == w) return s;
  return std::nullopt;
}

std::array<double, 4> reach_of(const robot::RobotDescription* robot) {
  std::array<double, 4> reach{};
  if (!robot) return reach;
  if (robot->footprint.empty()) return {robot->radius, robot->radius, robot->radius, robot->radius};
  reach = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const robot::Point2D& p : robot->footprint) {
    reach[kFront] = std::max(reach[kFront], p.x);
    reach[kBack] = std::max(reach[kBack], -p.x);
    reach[kLeft] = std::max(reach[kLeft], p.y);
    reach[kRight] = std::max(reach[kRight], -p.y);
  }
  return reach;
}

Scene::Scene(const robot::SensorFrame& f, const Context& c, BeamDirections& beams)
    : frame(f), context(c), pose(best_pose(f)), reach(reach_of(c.robot)), beams_(beams) {}

bool Scene::bumper(Side side) const {
  const robot::Bumpers& b = frame.bumpers;
  return side == kFront ? b.front : side == kBack ? b.back : side == kLeft ? b.left : b.right;
}

// directions_of() of _common.lua.
const BeamDirections::Beams& BeamDirections::of(const robot::RangeScan& scan) {
  auto it = by_sensor_.find(scan.sensor);
  if (it != by_sensor_.end()) {
    const Beams& b = it->second;
    if (b.yaw == scan.mount.yaw && b.first == scan.angle_min && b.step == scan.angle_increment &&
        b.n == scan.ranges.size())
      return b;
  } else {
    it = by_sensor_.emplace(scan.sensor, Beams{}).first;
  }
  Beams& b = it->second;
  b = {scan.mount.yaw, scan.angle_min, scan.angle_increment, scan.ranges.size(), {}, {}};
  double first = scan.mount.yaw + scan.angle_min;
  for (size_t i = 0; i < b.n; ++i) {
    double a = first + static_cast<double>(i) * scan.angle_increment;
    b.cos.push_back(std::cos(a));
    b.sin.push_back(std::sin(a));
  }
  return b;
}

// clearances() of _common.lua.
std::array<double, 4> Scene::clearances(double half_width) const {
  const double rf = reach[kFront], rb = reach[kBack], rl = reach[kLeft], rr = reach[kRight];
  double bf = kHuge, bb = kHuge, bl = kHuge, br = kHuge;
  const double c = std::cos(half_width);
  const double c2 = c > 0 ? c * c : 0;
  for (const robot::RangeScan& scan : frame.scans) {
    const BeamDirections::Beams& d = beams_.of(scan);
    const double mx = scan.mount.x, my = scan.mount.y, range_max = scan.range_max;
    for (size_t i = 0; i < scan.ranges.size(); ++i) {
      const double r = scan.ranges[i];
      if (!(r < range_max)) continue;
      const double x = mx + r * d.cos[i];
      const double y = my + r * d.sin[i];
      const double xx = x * x, yy = y * y;
      const double least = (xx + yy) * c2;
      if (x > 0) {
        if (xx >= least && x - rf < bf) bf = x - rf;
      } else if (xx >= least && -x - rb < bb) {
        bb = -x - rb;
      }
      if (y > 0) {
        if (yy >= least && y - rl < bl) bl = y - rl;
      } else if (yy >= least && -y - rr < br) {
        br = -y - rr;
      }
    }
  }
  return {bf > 0 ? bf : 0, bb > 0 ? bb : 0, bl > 0 ? bl : 0, br > 0 ? br : 0};
}

double Scene::clearance(Side side, double half_width) {
  for (const auto& [width, sides] : clearances_)
    if (width == half_width) return sides[side];
  clearances_.emplace_back(half_width, clearances(half_width));
  return clearances_.back().second[side];
}

std::unique_ptr<NativeModel> native_twin(std::string_view predicate) {
  if (predicate == "at") return std::make_unique<At>();
  if (predicate == "orientation") return std::make_unique<Orientation>();
  if (predicate == "movedBy") return std::make_unique<MovedBy>();
  if (predicate == "turnedBy") return std::make_unique<TurnedBy>();
  if (predicate == "objectSpotted") return std::make_unique<ObjectSpotted>();
  if (predicate == "adjacent") return std::make_unique<Adjacent>();
  if (predicate == "clear") return std::make_unique<Clear>();
  if (predicate == "obstacle") return std::make_unique<Obstacle>();
  if (predicate == "near") return std::make_unique<Near>();
  return nullptr;
}

}  // namespace spbd::perception
