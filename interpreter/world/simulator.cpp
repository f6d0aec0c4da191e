// The simulator: differential drive within limits, collisions, rangers, fiducials,
// Stage's odometry error, objects moving along waypoints.
#include "spbd/world/simulator.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "world/cache_lines.h"
#include "world/fan.h"
#include "world/geometry.h"
#include "world/lanes.h"
#include "world/ray_caster.h"
#include "world/worker_pool.h"

#if SPBD_VECTOR_LANES
#include <immintrin.h>
#endif

namespace spbd::world {

struct RayCasterHolder {
  RayCaster caster;
  Lanes lanes;  // the widest the world lets sensing use (World::max_lanes)
};

// A robot's ranger beams (all its lasers' and sonars', in the order of its sensors) and
// their ranges to the walls alone, which only change when the robot moves.
// A robot on the move has its walls cast only as far as the robots nearest to it let
// each beam see (`near` of them, their hits in `near_hits`): the walls are then kept for
// the next scan only if no beam was cut short.
struct alignas(64) Simulator::RangerBeams {
  size_t robot = 0;
  double reach = 0;              // the farthest any of its rangers or fiducial finders sees from its origin
  bool cast = false, jittered = false;  // jittered: bearing noise, so cast afresh each time
  bool cut_short = false;        // some walls were cast only up to a near robot
  Pose2D pose;                   // where the robot was when they were cast
  LineVector<Pose2D> sensor_at;  // each ranger's pose in the world
  LineVector<Point2D> heading;   // each beam's direction in the robot's frame
  LineVector<uint32_t> order;    // the other robots, nearest first when it last sensed
  LineVector<size_t> first;      // each ranger's first beam
  LineVector<size_t> lone;       // the beams of the rangers of one beam each (sonars) ...
  LineVector<size_t> lone_ranger;  // ... their rangers ...
  LineVector<double> lone_offset;  // ... and a bound on their sensors' distance from the robot's origin
  LineVector<double> dx, dy;     // each beam's direction in the world (from its ranger's sensor_at) ...
  LineVector<double> beam_reach;  // ... how far it reaches (less where a near robot cuts it short) ...
  LineVector<double> walls;      // ... and its range to the walls (cut short: at least the near hit)
  LineVector<RayFan> fans;       // each ranger's beams, as the caster takes them (into the arrays above, sized once)
  size_t near = 0;               // the first `near` of the nearby robots are in near_hits
  LineVector<double> near_hits;  // the nearest hit of those robots along each beam (or its range_max) ...
  LineVector<int32_t> near_robots;  // ... and the robot hit (-1: none)
  size_t rangers = 0;            // how many lasers and sonars the robot has
  size_t finders = 0;            // and fiducial finders
  int last_finder = -1;          // the last of them, by its index among the sensors (-1: none)
  LineVector<robot::FiducialDetection> detections;  // its (last) finder's, at step seen_at_[robot]
  LineVector<double> seen;       // every beam's range, before noise, at that step ...
  LineVector<int32_t> seen_robots;  // ... and the robot whose footprint it ends on (-1: a wall, an object, none)
  LineVector<float> readings;    // and its reading, with noise
};

// Another robot within reach of the one sensing, and its distance from that robot.
struct Simulator::Nearby {
  uint32_t index;
  double distance;
};

// What one thread needs while it senses a robot, overwritten for each robot it senses:
// the other robots and the objects near that robot, and the longest ranges by blocks.
struct alignas(64) Simulator::Scratch {
  std::vector<Nearby> nearby_robots;
  struct Other {
    uint32_t index;
    double squared;  // its distance squared
  };
  std::vector<Other> other_robots;  // every other robot, nearest first
  std::vector<uint32_t> nearby_objects;
  std::vector<double> range_maxima;
  // The nearby robots that may cross a ray in each of kSectors directions from a fiducial
  // finder, nearest first: positions in nearby_robots, sector k's from sector_start[k].
  struct Span {
    uint32_t robot;  // its position in nearby_robots
    int first, more;  // its first sector, and how many after it
  };
  std::vector<uint32_t> sector_start, sector_robots, sector_fill;
  std::vector<Span> sector_spans;
  // The markers a finder may see, nothing known to hide them yet: the rays to them
  // (directions, and reaches to 0.3 m short), the walls' ranges along them, and what the
  // robots and objects that may hide them need to be tried.
  std::vector<double> marker_dx, marker_dy, marker_reach, marker_walls;
  struct Marker {
    Point2D at;
    int id;
    double range;                 // from the finder
    double angle;                 // of the ray to it (approximate_atan2)
    int skip_object, skip_robot;  // its own object or robot
  };
  std::vector<Marker> markers;
  // Where the finder of the robot sensed is and looks, and the rays to its markers
  // (aim_at_markers(), for detect_markers()).
  struct Finder {
    Pose2D at;
    double hx, hy;  // its heading
    double beyond;  // from the robot's origin to the sensor, and on to any robot that could hide a marker
  } finder{};
  RayFan marker_rays;
  // The first scratch of a batch's (see_batch()): the fans of all its robots' scans.
  LineVector<RayFan> fans;
};

namespace {

bool is_ranger(const robot::SensorDescription& s) {
  using K = robot::SensorDescription::Kind;
  return s.kind == K::Laser || s.kind == K::Sonar;
}

// The farthest any of a robot's rangers or fiducial finders sees from its origin.
double sensing_reach(const robot::RobotDescription& d) {
  double reach = 0;
  for (const auto& s : d.sensors)
    if (is_ranger(s) || s.kind == robot::SensorDescription::Kind::Fiducial)
      reach = std::max(reach, std::hypot(s.mount.x, s.mount.y) + s.range_max);
  return reach;
}

}  // namespace

// A robot's moving state; in cache lines of its own, as act() writes one robot's command
// while the sensing threads read other robots' poses.
struct alignas(64) Simulator::Body {
  Pose2D pose;
  Pose2D odometry;
  robot::Velocity command;
  robot::Velocity velocity;
  robot::Bumpers bumpers;
  bool stalled = false;
  OdometryError integration_error;  // Stage draws it once per robot: uniform in [-e, e]
};

class Simulator::SimRobot : public robot::Robot {
 public:
  SimRobot(Simulator& sim, size_t index) : sim_(sim), index_(index) {}
  const robot::RobotDescription& description() const override {
    return sim_.world_.robots[index_].description;
  }
  robot::SensorFrame sense() override { return sim_.sense(index_); }
  void sense_into(robot::SensorFrame& frame) override { sim_.sense_into(index_, frame); }
  void act(robot::Velocity command) override { sim_.bodies_[index_].command = command; }
  // Steps the whole world: with several robots, one of them drives the clock.
  void wait(double seconds) override {
    double until = sim_.time() + seconds - sim_.world_.step * 1e-6;
    while (sim_.time() < until) sim_.step();
  }

 private:
  Simulator& sim_;
  size_t index_;
};

Simulator::Simulator(World world, uint64_t seed) : world_(std::move(world)), rng_(seed), seed_(seed) {
  const Lanes lanes = world_.max_lanes >= 8 ? Lanes::Wide : world_.max_lanes >= 4 ? Lanes::Vector : Lanes::Scalar;
  rays_ = std::make_unique<RayCasterHolder>(RayCasterHolder{RayCaster(world_.grid), lanes});
  for (size_t i = 0; i < world_.robots.size(); ++i) {
    const RobotSpec& spec = world_.robots[i];
    Body b;
    b.pose = spec.start;
    b.odometry = {0, 0, 0};  // odometry starts at zero where the robot starts, as on a real base
    b.integration_error = {(2 * uniform() - 1) * spec.odometry_error.x, (2 * uniform() - 1) * spec.odometry_error.y,
                           (2 * uniform() - 1) * spec.odometry_error.yaw};
    bodies_.push_back(b);
    positions_.push_back({b.pose.x, b.pose.y});
    marker_ids_.push_back(spec.fiducial_return);
    robot_shapes_.push_back(transform(b.pose, spec.description.footprint));
    double radius = 0;  // from the footprint itself: a description's radius may be unset
    for (Point2D p : spec.description.footprint) radius = std::max(radius, std::hypot(p.x, p.y));
    robot_radius_.push_back(radius);
    robot_orientation_.push_back(convex_orientation(spec.description.footprint));
    robots_.push_back(std::make_unique<SimRobot>(*this, i));
    ranger_beams_.push_back(RangerBeams{});
    ranger_beams_.back().robot = i;
    ranger_beams_.back().reach = sensing_reach(spec.description);
    for (size_t k = 0; k < spec.description.sensors.size(); ++k) {
      const robot::SensorDescription& s = spec.description.sensors[k];
      ranger_beams_.back().rangers += is_ranger(s);
      if (s.kind == robot::SensorDescription::Kind::Fiducial)
        ++ranger_beams_.back().finders, ranger_beams_.back().last_finder = static_cast<int>(k);
    }
    largest_robot_radius_ = std::max(largest_robot_radius_, radius);
    // A move's chord is no longer than its arc, |v| dt; and a little for rounding.
    farthest_move_ = std::max(farthest_move_, spec.description.limits.max_linear * world_.step * (1 + 1e-9));
  }
  for (const WorldObject& o : world_.objects) {
    double radius = 0;
    for (const auto& shape : o.shapes)
      for (Point2D p : shape) radius = std::max(radius, std::hypot(p.x, p.y));
    object_radius_.push_back(radius);
    object_poses_.push_back(o.pose);
    object_next_waypoint_.push_back(0);
    object_shapes_.push_back({});
  }
  for (size_t i = 0; i < world_.objects.size(); ++i)
    for (const auto& s : world_.objects[i].shapes) object_shapes_[i].push_back(transform(object_poses_[i], s));
  seen_at_ = std::make_unique<SeenAt[]>(bodies_.size());  // none seen yet
  unsigned threads = std::max(1u, world_.threads);
  scratch_.resize(threads * kBatch);
  if (threads > 1) pool_ = std::make_unique<WorkerPool>(threads);
}

Simulator::~Simulator() {
  try {
    settle();
  } catch (...) {  // a failure of sensing no one waits for any more
  }
}

unsigned Simulator::threads() const { return pool_ ? pool_->threads() : 1; }

size_t Simulator::robot_count() const { return robots_.size(); }
robot::Robot& Simulator::robot(size_t index) { return *robots_.at(index); }
Pose2D Simulator::true_pose(size_t i) const { return bodies_.at(i).pose; }
Pose2D Simulator::object_pose(size_t i) const { return object_poses_.at(i); }

void Simulator::put_robots_back() {
  for (size_t i = 0; i < bodies_.size(); ++i) place_robot(i, world_.robots[i].start);
}

void Simulator::place_robot(size_t i, Pose2D pose) {
  settle();
  Body& b = bodies_.at(i);
  b.pose = pose;
  b.velocity = b.command = {};
  b.bumpers = {}, b.stalled = false;
  positions_[i] = {b.pose.x, b.pose.y};
  robot_shapes_[i] = transform(b.pose, world_.robots[i].description.footprint);
  seen_at_[i].step.store(UINT64_MAX, std::memory_order_release);  // read at the old pose
}

void Simulator::reset_world() {
  put_robots_back();
  walks_from_ = time();
  for (size_t i = 0; i < world_.objects.size(); ++i) {
    object_poses_[i] = world_.objects[i].pose;
    object_next_waypoint_[i] = 0;
    object_shapes_[i].clear();
    for (const auto& s : world_.objects[i].shapes) object_shapes_[i].push_back(transform(object_poses_[i], s));
  }
}

robot::Robot* Simulator::find_robot(const std::string& name) {
  for (size_t i = 0; i < robots_.size(); ++i)
    if (world_.robots[i].description.name == name) return robots_[i].get();
  return nullptr;
}

// Uniform in [0, 1), from the raw bits: the same on every standard library.
double Simulator::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

// A robot's move of this step, planned before the robots move in turn: its velocities,
// its pose and footprint if nothing stops it, and the wall or object that would (which
// the other robots' moves do not change).
struct alignas(64) Simulator::Move {
  double v = 0, w = 0;
  Pose2D next;
  std::vector<Point2D> footprint;  // at `next` (kept: no allocation a move; swapped into robot_shapes_)
  Point2D centre;                  // of the footprint's bounding box ...
  double half_diagonal = 0;        // ... and half its diagonal
  bool moving = false;
  int blocker = kFree;             // kFree, kWall, or the object's index
  LineVector<uint32_t> near;       // if none: the robots that may be in the way, in order
  size_t robot_hit = 0;            // the robot in the way, if any
  Point2D contact;
  static constexpr int kFree = -2, kWall = -1;
};

// The objects move, then the robots in turn, each stopped by walls, objects and the
// robots as they stand (those before it have moved). Walls and objects are tried for all
// robots first, on the pool's threads if there are several (they read the world as it
// is and write only their own robot's move).
void Simulator::step() {
  settle();
  for (size_t i = 0; i < world_.objects.size(); ++i) move_object(i);
  moves_.resize(bodies_.size());
  if (pool_ && bodies_.size() > 1) pool_->run(bodies_.size(), [this](size_t i, unsigned) { plan_move(i); });
  else
    for (size_t i = 0; i < bodies_.size(); ++i) plan_move(i);
  for (size_t i = 0; i < bodies_.size(); ++i) move_robot(i);
  ++steps_;
  see_ahead();
}

namespace {

// Moves `current` toward `target` by at most `max_change`.
double approach(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}

// Exact integration of a constant (v, w) over dt.
Pose2D integrate(const Pose2D& p, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) return {p.x + v * dt * std::cos(p.yaw), p.y + v * dt * std::sin(p.yaw), p.yaw};
  double yaw = p.yaw + w * dt, r = v / w;
  return {p.x + r * (std::sin(yaw) - std::sin(p.yaw)), p.y - r * (std::cos(yaw) - std::cos(p.yaw)),
          normalize_angle(yaw)};
}

robot::Bumpers bumper_at(const Pose2D& pose, Point2D contact) {
  double bearing = normalize_angle(std::atan2(contact.y - pose.y, contact.x - pose.x) - pose.yaw);
  robot::Bumpers b;
  double q = std::numbers::pi / 4;
  if (std::abs(bearing) <= q) b.front = true;
  else if (std::abs(bearing) >= 3 * q) b.back = true;
  else if (bearing > 0) b.left = true;
  else b.right = true;
  return b;
}

}  // namespace

// Robot i's move within its limits, and the wall or object in its way if any.
void Simulator::plan_move(size_t i) {
  const Body& b = bodies_[i];
  Move& m = moves_[i];
  const robot::MotionLimits& lim = world_.robots[i].description.limits;
  double dt = world_.step;
  double v_target = std::clamp(b.command.linear, -lim.max_linear, lim.max_linear);
  double w_target = std::clamp(b.command.angular, -lim.max_angular, lim.max_angular);
  m.v = approach(b.velocity.linear, v_target, lim.max_linear_accel * dt);
  m.w = approach(b.velocity.angular, w_target, lim.max_angular_accel * dt);
  m.next = integrate(b.pose, m.v, m.w, dt);
  const auto& footprint = world_.robots[i].description.footprint;
  m.footprint.resize(footprint.size());
  for (size_t k = 0; k < footprint.size(); ++k) m.footprint[k] = to_world(m.next, footprint[k]);
  m.moving = m.v != 0 || m.w != 0;
  m.blocker = Move::kFree;
  m.near.clear();
  if (m.moving) find_blocker(m);
  if (m.moving && m.blocker == Move::kFree) find_robots_near(i, m);
}

// The robots that move m of robot `self` might overlap when it is made (those before it
// having moved by then), in order: every robot whose origin is near enough as the step
// began, allowing for the farthest a robot moves in a step. blocked_by_robot() tries
// these alone, and finds what trying every robot would.
void Simulator::find_robots_near(size_t self, Move& m) const {
  double reach = m.half_diagonal + largest_robot_radius_ + farthest_move_ + 1e-6, limit = reach * reach;
  for (size_t j = 0; j < positions_.size(); ++j) {  // where the robots are before any moves
    double dx = positions_[j].x - m.centre.x, dy = positions_[j].y - m.centre.y;
    if (dx * dx + dy * dy <= limit && j != self) m.near.push_back(static_cast<uint32_t>(j));
  }
}

void Simulator::move_robot(size_t i) {
  Body& b = bodies_[i];
  Move& m = moves_[i];
  double dt = world_.step;
  if (m.moving && (m.blocker != Move::kFree || blocked_by_robot(m))) {
    // A collision stops the robot where it was; the bumper on that side is pressed.
    b.bumpers = bumper_at(b.pose, m.contact);
    if (!b.stalled) collisions_.push_back({time() + dt, world_.robots[i].description.name, blocker_name(m), b.pose});
    b.stalled = true;
    b.velocity = {0, 0};
    return;
  }
  if (m.moving) b.bumpers = {}, b.stalled = false;
  b.pose = m.next;
  positions_[i] = {b.pose.x, b.pose.y};
  robot_shapes_[i].swap(m.footprint);
  b.velocity = {m.v, m.w};
  // Stage's odometry: each motion integrated with a fixed error fraction per axis.
  const OdometryError& e = b.integration_error;
  b.odometry = integrate(b.odometry, m.v * (1 + e.x), m.w * (1 + e.yaw), dt);
}

void Simulator::move_object(size_t i) {
  const WorldObject& o = world_.objects[i];
  if (!o.motion || o.motion->waypoints.empty()) return;
  const Motion& m = *o.motion;
  Pose2D& p = object_poses_[i];
  size_t& next = object_next_waypoint_[i];
  double left = m.speed * world_.step;
  if (m.start_after > 0) {
    // It waits where it stands until start_after, and walks the rest of that step.
    double begin = time() - walks_from_, end = begin + world_.step;
    if (end <= m.start_after) return;
    if (begin < m.start_after) left = m.speed * (end - m.start_after);
  }
  while (left > 0 && next < m.waypoints.size()) {
    Point2D goal = m.waypoints[next];
    double dx = goal.x - p.x, dy = goal.y - p.y, d = std::hypot(dx, dy);
    if (d > 1e-12) p.yaw = std::atan2(dy, dx);
    if (d > left) {
      p.x += dx / d * left, p.y += dy / d * left;
      left = 0;
    } else {
      p.x = goal.x, p.y = goal.y;
      left -= d;
      ++next;
      if (next == m.waypoints.size() && m.repeat) next = 0;
      if (d < 1e-12 && m.waypoints.size() == 1) break;
    }
  }
  object_shapes_[i].clear();
  for (const auto& s : o.shapes) object_shapes_[i].push_back(transform(p, s));
}

// The wall or object (obstacle_return) that move m's footprint overlaps, if any, into
// m.blocker and m.contact; and the footprint's bounding box, for blocked_by_robot().
void Simulator::find_blocker(Move& m) const {
  const OccupancyGrid& g = world_.grid;
  const std::vector<Point2D>& fp = m.footprint;
  double min_x = fp[0].x, max_x = fp[0].x, min_y = fp[0].y, max_y = fp[0].y;
  for (Point2D p : fp) min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x), min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  m.centre = {(min_x + max_x) / 2, (min_y + max_y) / 2};
  m.half_diagonal = std::hypot(max_x - min_x, max_y - min_y) / 2;
  // The clearance holds from anywhere in the cell of the centre; a cell's margin for rounding.
  if (rays_->caster.clearance(m.centre.x, m.centre.y) <= m.half_diagonal + g.resolution()) {
    for (int y = g.cell_y(min_y); y <= g.cell_y(max_y); ++y)
      for (int x = g.cell_x(min_x); x <= g.cell_x(max_x); ++x) {
        if (!g.occupied(x, y)) continue;
        double r = g.resolution();
        double x0 = g.origin_x() + x * r, y0 = g.origin_y() + y * r;
        Point2D cell[4] = {{x0, y0}, {x0 + r, y0}, {x0 + r, y0 + r}, {x0, y0 + r}};
        if (polygons_overlap(fp, cell)) {
          m.blocker = Move::kWall;
          m.contact = {g.origin_x() + (x + 0.5) * r, g.origin_y() + (y + 0.5) * r};
          return;
        }
      }
  }
  for (size_t i = 0; i < world_.objects.size(); ++i) {
    if (!world_.objects[i].obstacle_return) continue;
    for (const auto& shape : object_shapes_[i])
      if (polygons_overlap(fp, shape)) {
        m.blocker = static_cast<int>(i);
        m.contact = {object_poses_[i].x, object_poses_[i].y};
        return;
      }
  }
}

// Does move m overlap another robot where it stands now (of those in m.near, the first)?
// If so, m.blocker is kFree still, and m.contact is that robot's position (blocker_name()
// names it).
bool Simulator::blocked_by_robot(Move& m) const {
  for (uint32_t j : m.near) {
    const Pose2D& o = bodies_[j].pose;
    double dx = o.x - m.centre.x, dy = o.y - m.centre.y, limit = m.half_diagonal + robot_radius_[j] + 1e-9;
    if (dx * dx + dy * dy > limit * limit) continue;
    if (polygons_overlap(m.footprint, robot_shapes_[j])) {
      m.contact = {bodies_[j].pose.x, bodies_[j].pose.y};
      m.robot_hit = j;
      return true;
    }
  }
  return false;
}

// What stopped move m: "wall", an object's name or a robot's.
std::string Simulator::blocker_name(const Move& m) const {
  if (m.blocker == Move::kWall) return "wall";
  if (m.blocker >= 0) return world_.objects[static_cast<size_t>(m.blocker)].name;
  return world_.robots[m.robot_hit].description.name;
}

// What of a robot's beams never changes, found at its first scan: each ranger's first
// beam, each beam's direction in the robot's frame (its ranger's mount and bearing), and
// the rangers of one beam each (sonars) with how far their sensors are from the origin.
void Simulator::lay_out(RangerBeams& b, const robot::RobotDescription& d) {
  size_t beam = 0;
  for (const auto& s : d.sensors) {
    if (!is_ranger(s)) continue;
    int n = std::max(1, s.samples);
    double angle_min = n > 1 ? -s.fov / 2 : 0, increment = n > 1 ? s.fov / (n - 1) : 0;
    b.first.push_back(beam);
    if (n == 1) {
      b.lone.push_back(beam), b.lone_ranger.push_back(b.first.size() - 1);
      b.lone_offset.push_back(std::hypot(s.mount.x, s.mount.y) + 1e-9);
    }
    for (int k = 0; k < n; ++k, ++beam) {
      double a = s.mount.yaw + angle_min + k * increment;
      b.heading.push_back({std::cos(a), std::sin(a)});
    }
  }
  b.sensor_at.resize(b.first.size());
  b.dx.resize(beam), b.dy.resize(beam), b.beam_reach.resize(beam), b.walls.resize(beam);
  for (size_t r = 0; r < b.first.size(); ++r) {  // their origins are set at each scan
    size_t first = b.first[r], n = (r + 1 < b.first.size() ? b.first[r + 1] : beam) - first;
    b.fans.push_back({0, 0, &b.dx[first], &b.dy[first], &b.beam_reach[first], &b.walls[first], n});
  }
}

// Robot i's ranger beams laid out for this step's scan: true if their ranges to the
// walls are to be cast (its fans, b.fans, then cast by the caller), false if those of
// the last scan still hold: it has not moved since (and its bearings are not noisy, and
// they were not cut short). find_nearby(i) has been called.
bool Simulator::lay_out_scan(size_t i, Scratch& scratch) const {
  RangerBeams& b = ranger_beams_[i];
  const Pose2D& pose = bodies_[i].pose;
  bool still = b.cast && pose.x == b.pose.x && pose.y == b.pose.y && pose.yaw == b.pose.yaw;
  if (still && !b.jittered && !b.cut_short) {
    b.near = 0;  // the near robots may have moved: every robot is tried at the scan
    return false;
  }
  // Each beam's direction in the robot's frame is fixed (its ranger's mount, its bearing):
  // found once; in the world it is that turned by the robot's heading, one cosine and
  // sine for all of them. Noisy bearings are drawn afresh each time.
  if (b.heading.empty()) lay_out(b, world_.robots[i].description);
  b.jittered = false;
  size_t beam = 0, ranger = 0;
  const Frame robot_frame(pose);
  // Through plain pointers, so that the compiler knows the arrays apart.
  double *dx = b.dx.data(), *dy = b.dy.data(), *reach = b.beam_reach.data();
  const Point2D* heading = b.heading.data();
  const double c = robot_frame.c, sn = robot_frame.s;
  for (const auto& s : world_.robots[i].description.sensors) {
    if (!is_ranger(s)) continue;
    const Pose2D at = robot_frame.compose(s.mount);
    const int n = std::max(1, s.samples);
    const double angle_min = n > 1 ? -s.fov / 2 : 0, increment = n > 1 ? s.fov / (n - 1) : 0;
    const double spacing = s.fov / std::max(n - 1, 1);  // Stage's, for bearing noise
    b.fans[ranger].x = at.x, b.fans[ranger].y = at.y;
    b.sensor_at[ranger++] = at;
    const size_t from = beam;
    beam += static_cast<size_t>(n);
    for (size_t k = from; k < beam; ++k) reach[k] = s.range_max;
    if (s.noise.angular == 0) {  // a loop the compiler does several beams at a time
      for (size_t k = from; k < beam; ++k)
        dx[k] = c * heading[k].x - sn * heading[k].y, dy[k] = sn * heading[k].x + c * heading[k].y;
    } else {
      for (size_t k = from; k < beam; ++k) {
        double a = at.yaw + angle_min + static_cast<double>(k - from) * increment;
        a += spacing * s.noise.angular * (2 * noise_uniform(i, k, 0) - 1) * 0.5;
        dx[k] = std::cos(a), dy[k] = std::sin(a);
      }
    }
    b.jittered = b.jittered || s.noise.angular != 0;
  }
  // Standing still, the walls are cast in full once and kept; on the move, only as far as
  // the nearest robots let each beam see.
  b.near = 0, b.cut_short = false;
  if (!still || b.jittered) cut_at_near_robots(b, scratch);
  // Rays cut short keep their shorter reach: they are laid out afresh at the next scan.
  b.pose = pose, b.cast = true;
  return true;
}

// The nearest hits of the robots near robot b.robot (those within kNear of it) along each
// of its beams, and the rays cut short there (their max_range, until they are laid out
// again). A wall beyond such a hit is never seen, so its range need not be found: the
// scan is min(walls, hits) whether the walk stops at the hit or goes on to the wall, as
// long as the walk stops a margin past the hit (the margin keeps a wall just before the
// hit from being taken for the hit by rounding).
void Simulator::cut_at_near_robots(RangerBeams& b, Scratch& scratch) const {
  constexpr double kNear = 2.5;  // metres from the robot's origin to another's
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  while (b.near < nearby.size() && nearby[b.near].distance <= kNear) ++b.near;
  if (b.near == 0) return;
  b.near_hits.assign(b.beam_reach.begin(), b.beam_reach.end());
  b.near_robots.assign(b.beam_reach.size(), -1);
  size_t ranger = 0;
  for (const auto& s : world_.robots[b.robot].description.sensors) {
    if (!is_ranger(s)) continue;
    int n = std::max(1, s.samples);
    double angle_min = n > 1 ? -s.fov / 2 : 0, increment = n > 1 ? s.fov / (n - 1) : 0;
    size_t first = b.first[ranger++];
    if (n > 1)
      add_robots(b, scratch, b.sensor_at[ranger - 1], angle_min, increment, &b.near_hits[first], &b.near_robots[first],
                 static_cast<size_t>(n), first, 0, b.near);
  }
  add_robots_to_lone_beams(b, scratch, b.near_hits.data(), b.near_robots.data(), 0, b.near);
  for (size_t k = 0; k < b.beam_reach.size(); ++k) {
    double hit = b.near_hits[k];
    if (hit >= b.beam_reach[k]) continue;
    b.beam_reach[k] = std::min(b.beam_reach[k], hit + 1e-6 + hit * 1e-9);
    b.cut_short = true;
  }
}

namespace {

// Sorts robots nearly in order (as the order of the last step is) by insertion, in a
// pass or two; the ones far out of order (robots that jumped, the first time) by sort.
template <class Robots>
void sort_by_distance(Robots& robots) {
  size_t shifts = 0, most = 4 * robots.size() + 16;
  for (size_t k = 1; k < robots.size() && shifts <= most; ++k) {
    auto robot = robots[k];
    size_t m = k;
    for (; m > 0 && robots[m - 1].squared > robot.squared; --m, ++shifts) robots[m] = robots[m - 1];
    robots[m] = robot;
  }
  if (shifts > most)
    std::sort(robots.begin(), robots.end(), [](const auto& a, const auto& b) { return a.squared < b.squared; });
}

}  // namespace

// The other robots and the objects that robot i's rangers may see: those within reach,
// robots nearest first (so that a near one shortens the beams before far ones are tried).
// Every other robot is sorted in the order it had when robot i last sensed: robots move
// little in a step, so that order is nearly right.
void Simulator::find_nearby(size_t i, Scratch& scratch) const {
  const Pose2D& at = bodies_[i].pose;
  double reach = ranger_beams_[i].reach;
  LineVector<uint32_t>& order = ranger_beams_[i].order;
  if (order.empty())
    for (size_t j = 0; j < bodies_.size(); ++j)
      if (j != i) order.push_back(static_cast<uint32_t>(j));
  std::vector<Scratch::Other>& everyone = scratch.other_robots;
  everyone.resize(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    uint32_t j = order[k];
    double dx = positions_[j].x - at.x, dy = positions_[j].y - at.y;
    everyone[k] = {j, dx * dx + dy * dy};
  }
  sort_by_distance(everyone);
  std::vector<Nearby>& nearby = scratch.nearby_robots;
  std::vector<uint32_t>& objects_near = scratch.nearby_objects;
  nearby.clear();
  for (size_t k = 0; k < everyone.size(); ++k) {
    const Scratch::Other& other = everyone[k];
    order[k] = other.index;
    double limit = reach + robot_radius_[other.index];
    if (other.squared <= limit * limit) nearby.push_back({other.index, std::sqrt(other.squared)});
  }
  objects_near.clear();
  for (size_t k = 0; k < world_.objects.size(); ++k) {
    double dx = object_poses_[k].x - at.x, dy = object_poses_[k].y - at.y, limit = reach + object_radius_[k];
    if (world_.objects[k].ranger_return && dx * dx + dy * dy <= limit * limit) objects_near.push_back(static_cast<uint32_t>(k));
  }
}

// Objects in front of the walls along the beams [first, first + n) from `from` (in
// beams.seen).
void Simulator::add_objects(RangerBeams& beams, const Scratch& scratch, Point2D from, size_t first, size_t n) const {
  for (uint32_t k : scratch.nearby_objects) {
    Point2D c{object_poses_[k].x, object_poses_[k].y};
    for (size_t b = first; b < first + n; ++b) {
      double& best = beams.seen[b];
      if (!ray_near_circle(from, beams.dx[b], beams.dy[b], best, c, object_radius_[k])) continue;
      for (const auto& shape : object_shapes_[k])
        if (auto t = ray_hits_polygon(from, beams.dx[b], beams.dy[b], shape); t && *t < best)
          best = *t, beams.seen_robots[b] = -1;
    }
  }
}

namespace {

// atan2 to within 1e-5 radians without a library call: to choose which beams to try,
// with a margin far wider than that.
double approximate_atan2(double y, double x) {
  double ax = std::abs(x), ay = std::abs(y), big = std::max(ax, ay), small = std::min(ax, ay);
  if (big == 0) return 0;
  double a = small / big, s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = std::numbers::pi / 2 - r;
  if (x < 0) r = std::numbers::pi - r;
  return y < 0 ? -r : r;
}

// The beams k in [0, n) of a scan (bearing angle_min + k * increment) that pass within
// `half` of bearing `centre` (all relative to the sensor, centre in (-3 pi, 3 pi)), in up
// to three runs (the bearing may be seen a turn either way), as [first, last] pairs.
// Which beams to try need not be exact (the margin is far wider than rounding): it
// multiplies by per_radian (1 / increment), and rounds in beams of [0, n - 1] alone.
int beams_within(double centre, double half, double angle_min, double per_radian, size_t n, size_t (&runs)[3][2]) {
  if (centre > std::numbers::pi) centre -= 2 * std::numbers::pi;
  else if (centre < -std::numbers::pi) centre += 2 * std::numbers::pi;
  double last_beam = static_cast<double>(n - 1);
  double low = (centre - half - angle_min) * per_radian, high = (centre + half - angle_min) * per_radian;
  double turn = 2 * std::numbers::pi * per_radian;
  int count = 0;
  for (double shift : {-turn, 0.0, turn}) {
    double first = low + shift, last = high + shift;
    if (last < 0 || first > last_beam) continue;
    first = std::max(0.0, first), last = std::min(last_beam, last);
    auto from = static_cast<size_t>(first), to = static_cast<size_t>(last);  // floors, as both are >= 0
    from += static_cast<double>(from) < first;                                // ceil
    if (from > to) continue;
    runs[count][0] = from, runs[count][1] = to;
    ++count;
  }
  return count;
}

}  // namespace

namespace {

// The longest of ranges[b] over each block of kBeamBlock beams: an upper bound that
// stays one while robots in front of the walls shorten the ranges, and is renewed where
// a robot was tried, so that the robots behind it are passed over.
constexpr size_t kBeamBlock = 8;

static_assert(kBeamBlock == 8, "renew_maxima() takes a whole block's maximum as a tree of eight");

// The maxima of the blocks that beams [from, to] are in. (A whole block's as a tree: its
// maxima are independent of each other, where a loop's wait on each other.)
void renew_maxima(const double* ranges, size_t n, std::vector<double>& maxima, size_t from, size_t to) {
  for (size_t block = from / kBeamBlock, first = block * kBeamBlock; first <= to; ++block, first += kBeamBlock) {
    const double* r = ranges + first;
    double m = 0;
    if (first + kBeamBlock <= n) {
      double low = std::max(std::max(r[0], r[1]), std::max(r[2], r[3]));
      double high = std::max(std::max(r[4], r[5]), std::max(r[6], r[7]));
      m = std::max(low, high);
    } else {
      for (size_t b = first; b < n; ++b) m = std::max(m, ranges[b]);
    }
    maxima[block] = m;
  }
}

void block_maxima(const double* ranges, size_t n, std::vector<double>& maxima) {
  maxima.resize((n + kBeamBlock - 1) / kBeamBlock);
  renew_maxima(ranges, n, maxima, 0, n - 1);
}

double longest(const std::vector<double>& maxima, size_t first, size_t last) {
  double m = 0;
  for (size_t k = first / kBeamBlock; k <= last / kBeamBlock; ++k) m = std::max(m, maxima[k]);
  return m;
}

}  // namespace

// Other robots in front of the walls and objects along a scan's n beams (from `first` of
// beams.dx and dy, from `at`, their ranges so far in `ranges`): for each of the nearby robots
// [begin, end), nearest first, only the beams that its bounding circle covers, seen from
// the sensor, and none once robots are farther than any of those beams reaches.
void Simulator::add_robots(const RangerBeams& beams, Scratch& scratch, Pose2D at, double angle_min, double increment,
                           double* ranges, int32_t* hit_robots, size_t n, size_t first, size_t begin, size_t end) const {
  constexpr double kMargin = 1e-3;  // radians, against the approximate bearings
  double per_radian = increment > 0 ? 1 / increment : 0;
  std::vector<double>& maxima = scratch.range_maxima;
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  block_maxima(ranges, n, maxima);
  // From the robot's origin to the sensor, and on to anything its beams reach.
  double ox = at.x - bodies_[beams.robot].pose.x, oy = at.y - bodies_[beams.robot].pose.y;
  double offset = std::sqrt(ox * ox + oy * oy) + 1e-9;  // a bound is all it needs to be
  double reach = longest(maxima, 0, n - 1) + offset + largest_robot_radius_;
  // A scan of at most half a turn about the heading sees nothing wholly behind it.
  double last = angle_min + static_cast<double>(n - 1) * increment;
  bool ahead_only = angle_min >= -std::numbers::pi / 2 && last <= std::numbers::pi / 2;
  double hx = ahead_only ? std::cos(at.yaw) : 0, hy = ahead_only ? std::sin(at.yaw) : 0;
  // The beams all start at the sensor: a fan.
  const Fan fan{at.x, at.y, &beams.dx[first], &beams.dy[first], ranges, hit_robots};
  for (size_t k = begin; k < end; ++k) {
    const Nearby& near = nearby[k];
    if (near.distance > reach) break;
    size_t j = near.index;
    double r = robot_radius_[j];
    Point2D c = positions_[j];
    double vx = c.x - at.x, vy = c.y - at.y, d2 = vx * vx + vy * vy;
    if (ahead_only && vx * hx + vy * hy < -r - 1e-9) continue;
    size_t runs[3][2] = {{0, n - 1}};
    int count = 1;
    double d = std::sqrt(d2), nearest = d - r;  // of the robot's circle from the sensor
    if (increment > 0 && d > r) {
      double centre = approximate_atan2(vy, vx) - at.yaw;
      // The circle's half-width seen from the sensor, asin(r / d): at most x + x^3 / 4
      // for x = r / d up to 1 / 2 (the series of asin), without an arc tangent.
      double x = r / d;
      double half = (x <= 0.5 ? x + x * x * x / 4 : approximate_atan2(r, std::sqrt(d2 - r * r))) + kMargin;
      count = beams_within(centre, half, angle_min, per_radian, n, runs);
    }
    // The edges it turns toward the sensor, the origin of all these beams (a ray enters
    // before it leaves): found once, at the first beam that may hit it
    // (ray_hits_polygon for a shape of many vertices).
    for (int run = 0; run < count; ++run)
      if (nearest <= longest(maxima, runs[run][0], runs[run][1])) {
        if (hit_footprint(fan, runs[run][0], runs[run][1], c, r, nearest, robot_shapes_[j], robot_orientation_[j],
                          static_cast<int32_t>(j), rays_->lanes))
          renew_maxima(ranges, n, maxima, runs[run][0], runs[run][1]);
      }
  }
}

// Other robots along the beams of the rangers that cast one beam each (sonars, their
// ranges in ranges[beam]): each beam meets the nearby robots [begin, end) nearest first,
// as add_robots would give them: ray_near_circle, then every edge of the footprint (for
// a single beam, finding the faces turned to it costs more than the edges they spare,
// Dec 15 2026); it stops at the first robot beyond its reach (add_robots' bound, for
// this beam alone), which shrinks as robots shorten the beam: a short beam meets a few.
void Simulator::add_robots_to_lone_beams(const RangerBeams& beams, const Scratch& scratch, double* ranges,
                                         int32_t* hit_robots, size_t begin, size_t end) const {
#if SPBD_VECTOR_LANES
  if (rays_->lanes == Lanes::Wide && wide_lanes_available())
    return add_robots_to_lone_beams_by_eight(beams, scratch, ranges, hit_robots, begin, end);
#endif
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  for (size_t m = 0; m < beams.lone.size(); ++m) {
    size_t beam = beams.lone[m];
    const Pose2D& from = beams.sensor_at[beams.lone_ranger[m]];
    const double dx = beams.dx[beam], dy = beams.dy[beam];
    double& best = ranges[beam];
    double beyond = beams.lone_offset[m] + largest_robot_radius_;
    for (size_t k = begin; k < end && nearby[k].distance <= best + beyond; ++k) {
      size_t j = nearby[k].index;
      Point2D o{from.x, from.y}, c = positions_[j];
      if (!ray_near_circle(o, dx, dy, best, c, robot_radius_[j])) continue;
      const std::vector<Point2D>& shape = robot_shapes_[j];
      auto t = ray_hits_polygon(o, dx, dy, shape);
      if (t && *t < best) best = *t, hit_robots[beam] = static_cast<int32_t>(j);
    }
  }
}

#if SPBD_VECTOR_LANES
// add_robots_to_lone_beams() eight beams at a time by AVX-512: each nearby robot in turn,
// nearest first, against the beams that still reach it, ray_near_circle()'s arithmetic in
// eight lanes; the footprint tried beam by beam for those it passes near. Each beam meets
// the same robots in the same order as in the plain loop, and stops where that stops (its
// reach only shrinks, and the robots come nearest first): the same bits.
__attribute__((target("avx2,avx512f,avx512vl"))) void Simulator::add_robots_to_lone_beams_by_eight(
    const RangerBeams& beams, const Scratch& scratch, double* ranges, int32_t* hit_robots, size_t begin,
    size_t end) const {
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  for (size_t first = 0; first < beams.lone.size(); first += 8) {
    const size_t count = std::min<size_t>(8, beams.lone.size() - first);
    alignas(64) double ox[8] = {}, oy[8] = {}, dx[8] = {}, dy[8] = {}, best[8] = {}, beyond[8] = {};
    for (size_t m = 0; m < count; ++m) {
      const size_t beam = beams.lone[first + m];
      const Pose2D& from = beams.sensor_at[beams.lone_ranger[first + m]];
      ox[m] = from.x, oy[m] = from.y, dx[m] = beams.dx[beam], dy[m] = beams.dy[beam];
      best[m] = ranges[beam], beyond[m] = beams.lone_offset[first + m] + largest_robot_radius_;
    }
    const __m512d vox = _mm512_load_pd(ox), voy = _mm512_load_pd(oy);
    const __m512d vdx = _mm512_load_pd(dx), vdy = _mm512_load_pd(dy), vbeyond = _mm512_load_pd(beyond);
    __m512d vbest = _mm512_load_pd(best);
    auto active = static_cast<__mmask8>((1u << count) - 1);
    for (size_t k = begin; k < end; ++k) {
      active &= _mm512_cmp_pd_mask(_mm512_set1_pd(nearby[k].distance), _mm512_add_pd(vbest, vbeyond), _CMP_LE_OQ);
      if (active == 0) break;
      const size_t j = nearby[k].index;
      const __m512d r = _mm512_set1_pd(robot_radius_[j]), minus_r = _mm512_set1_pd(-robot_radius_[j]);
      const __m512d vx = _mm512_sub_pd(_mm512_set1_pd(positions_[j].x), vox);
      const __m512d vy = _mm512_sub_pd(_mm512_set1_pd(positions_[j].y), voy);
      const __m512d along = _mm512_add_pd(_mm512_mul_pd(vx, vdx), _mm512_mul_pd(vy, vdy));
      const __m512d across = _mm512_sub_pd(_mm512_mul_pd(vx, vdy), _mm512_mul_pd(vy, vdx));
      unsigned near = active & _mm512_cmp_pd_mask(along, minus_r, _CMP_GE_OQ) &
                      _mm512_cmp_pd_mask(along, _mm512_add_pd(vbest, r), _CMP_LE_OQ) &
                      _mm512_cmp_pd_mask(_mm512_abs_pd(across), r, _CMP_LE_OQ);
      if (near == 0) continue;
      const std::vector<Point2D>& shape = robot_shapes_[j];
      for (; near != 0; near &= near - 1) {
        const int m = std::countr_zero(near);
        auto t = ray_hits_polygon({ox[m], oy[m]}, dx[m], dy[m], shape);
        if (t && *t < best[m]) best[m] = *t, hit_robots[beams.lone[first + m]] = static_cast<int32_t>(j);
      }
      vbest = _mm512_load_pd(best);
    }
    for (size_t m = 0; m < count; ++m) ranges[beams.lone[first + m]] = best[m];
  }
}
#endif

// A uniform draw in [0, 1) that depends only on the seed, the step, the robot, its beam
// and which draw it is (SplitMix64's mixing): a frame is the same however often and in
// whatever order the robots sense, and no other draw of the simulator moves.
double Simulator::noise_uniform(size_t robot_index, size_t beam, uint64_t draw) const {
  auto mix = [](uint64_t z) {
    z += 0x9e3779b97f4a7c15u;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
  };
  uint64_t h = mix(mix(mix(mix(seed_) ^ steps_) ^ robot_index) ^ ((static_cast<uint64_t>(beam) << 2) | draw));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Stage 4's ranger noise on a reading that hit something (a reading at range_max
// stays): the range times `proportional` times a uniform draw in [-1, 1), plus a
// Gaussian of variance `constant`; then kept within [range_min, range_max]. The draws
// are a hash of (seed, step, robot, beam), so it is the same on whichever thread.
double Simulator::noisy(size_t i, const robot::SensorDescription& s, size_t beam, double r) const {
  const auto& noise = s.noise;
  if ((noise.constant == 0 && noise.proportional == 0) || r >= s.range_max) return r;
  double error = r * noise.proportional * (2 * noise_uniform(i, beam, 1) - 1);
  if (noise.constant != 0) {
    double u = 1 - noise_uniform(i, beam, 2), v = noise_uniform(i, beam, 3);  // Box-Muller, u in (0, 1]
    error += std::sqrt(noise.constant * -2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
  }
  return std::clamp(r + error, s.range_min, s.range_max);
}

// What robot i's rangers see before noise, every beam of them in its beams' `seen`: the
// walls, the robots near and far, the objects. Each beam meets them in the same order as
// it always has (walls, near robots, objects, the other robots nearest first).
void Simulator::see(size_t i, Scratch& scratch) const {
  RangerBeams& beams = ranger_beams_[i];
  LineVector<double>& ranges = beams.seen;
  LineVector<int32_t>& robots = beams.seen_robots;
  const size_t beam_count = beams.walls.size();
  ranges.resize(beam_count), robots.resize(beam_count);
  if (beams.near > 0) {  // the nearer of the walls and the near robots, in one pass
    for (size_t k = 0; k < beam_count; ++k) {
      bool nearer = beams.near_hits[k] < beams.walls[k];
      ranges[k] = nearer ? beams.near_hits[k] : beams.walls[k], robots[k] = nearer ? beams.near_robots[k] : -1;
    }
  } else {
    std::copy(beams.walls.begin(), beams.walls.end(), ranges.begin());
    std::fill(robots.begin(), robots.end(), -1);
  }
  size_t ranger = 0, nearby = scratch.nearby_robots.size();
  for (const auto& s : world_.robots[i].description.sensors) {
    if (!is_ranger(s)) continue;
    int n = std::max(1, s.samples);
    size_t first = beams.first[ranger++], count = static_cast<size_t>(n);
    add_objects(beams, scratch, {beams.sensor_at[ranger - 1].x, beams.sensor_at[ranger - 1].y}, first, count);
    if (n > 1)
      add_robots(beams, scratch, beams.sensor_at[ranger - 1], -s.fov / 2, s.fov / (n - 1), &ranges[first], &robots[first],
                 count, first, beams.near, nearby);
  }
  add_robots_to_lone_beams(beams, scratch, ranges.data(), robots.data(), beams.near, nearby);
}

// Robot i's readings of what see() found: the noise added (a hash of the seed, the
// step, the robot and the beam: the same on any thread), no nearer than range_min, as
// floats, every ranger's in beams.readings.
void Simulator::read(size_t i) const {
  RangerBeams& beams = ranger_beams_[i];
  beams.readings.resize(beams.seen.size());
  size_t ranger = 0;
  for (const auto& s : world_.robots[i].description.sensors) {
    if (!is_ranger(s)) continue;
    size_t first = beams.first[ranger++], count = static_cast<size_t>(std::max(1, s.samples));
    const double* seen = &beams.seen[first];
    float* out = &beams.readings[first];
    if (s.noise.constant == 0 && s.noise.proportional == 0) {  // noisy() would return each as it is
      for (size_t b = 0; b < count; ++b) out[b] = static_cast<float>(std::max(seen[b], s.range_min));
      continue;
    }
    for (size_t b = 0; b < count; ++b) out[b] = static_cast<float>(std::max(noisy(i, s, first + b, seen[b]), s.range_min));
  }
}

// The readings of this step of robots to_see_[first, end) (at most kBatch), found with a
// thread's kBatch scratches. Their scans' walls are cast together, then the rays to their
// markers, so that the ray caster's lanes stay full: one robot's scans are some forty
// rays to walk, and a cast's tail leaves lanes idle and its groups of lanes waiting on
// their cells.
// It reads the world as the step left it and writes those robots' beams alone (and the
// scratches): so robots are seen on several threads at once without a race, and each
// robot's readings are the same whichever robots it is seen with.
void Simulator::see_batch(size_t first, size_t end, Scratch* scratch) const {
  LineVector<RayFan>& fans = scratch[0].fans;
  fans.clear();
  for (size_t k = first; k < end; ++k) {
    const size_t i = to_see_[k];
    find_nearby(i, scratch[k - first]);
    const RangerBeams& beams = ranger_beams_[i];
    if (beams.rangers > 0 && lay_out_scan(i, scratch[k - first]))
      fans.insert(fans.end(), beams.fans.begin(), beams.fans.end());
  }
  rays_->caster.cast(fans, rays_->lanes);
  // Then what they see, and the rays to the markers their finders may see, cast together.
  fans.clear();
  for (size_t k = first; k < end; ++k) {
    const size_t i = to_see_[k];
    if (ranger_beams_[i].rangers > 0) {
      see(i, scratch[k - first]);
      read(i);
    }
    if (const robot::SensorDescription* finder = last_finder(i)) {
      aim_at_markers(i, *finder, scratch[k - first]);
      fans.push_back(scratch[k - first].marker_rays);
    }
  }
  rays_->caster.cast(fans, rays_->lanes);
  for (size_t k = first; k < end; ++k) {
    const size_t i = to_see_[k];
    if (const robot::SensorDescription* finder = last_finder(i))
      detect_markers(i, *finder, scratch[k - first], ranger_beams_[i]);
    seen_at_[i].step.store(steps_, std::memory_order_release);  // all of it written before
  }
}

// Robot i's last fiducial finder (a frame has one list of detections: the last
// finder's), or nullptr.
const robot::SensorDescription* Simulator::last_finder(size_t i) const {
  const int k = ranger_beams_[i].last_finder;
  return k < 0 ? nullptr : &world_.robots[i].description.sensors[static_cast<size_t>(k)];
}

// Without a pool: robot i's readings of this step, and those of the next robots not
// seen yet, a batch in all (a program that drives many robots senses them next; one that
// drives one has one with sensors).
void Simulator::see_from(size_t i) const {
  to_see_.assign(1, i);
  for (size_t j = i + 1; j < ranger_beams_.size() && to_see_.size() < kBatch; ++j)
    if (unseen(j)) to_see_.push_back(j);
  see_batch(0, to_see_.size(), scratch_.data());
}

// The pool's items: to_see_ in batches of batch_ robots, at most kBatch and at least two
// batches for each thread (so that the threads' shares stay even); how many.
size_t Simulator::batches() const {
  const size_t robots = to_see_.size(), shares = 2 * pool_->threads();
  batch_ = std::clamp<size_t>((robots + shares - 1) / shares, 1, kBatch);
  return (robots + batch_ - 1) / batch_;
}

// Item k of the pool's, seen with the worker's scratches.
void Simulator::see_item(size_t item, unsigned worker) const {
  const size_t first = item * batch_;
  see_batch(first, std::min(first + batch_, to_see_.size()), &scratch_[worker * kBatch]);
}

// The robots with sensors whose readings of this step are not found yet, into to_see_.
void Simulator::list_unseen() const {
  to_see_.clear();
  for (size_t i = 0; i < ranger_beams_.size(); ++i)
    if (unseen(i)) to_see_.push_back(i);
}

// Robot i has sensors, and its readings of this step are not found yet.
bool Simulator::unseen(size_t i) const {
  return (ranger_beams_[i].rangers > 0 || ranger_beams_[i].finders > 0) && !seen_this_step(i);
}

bool Simulator::seen_this_step(size_t i) const {
  return seen_at_[i].step.load(std::memory_order_acquire) == steps_;
}

// Every robot's readings and fiducials of this step, on the pool's threads: nothing else
// runs meanwhile (sense() waits), and nothing a step changes is written, so each robot's
// are as if it had sensed alone. to_see_ is written before the run and only read during it.
void Simulator::see_all() const {
  list_unseen();
  if (to_see_.size() == 1) return see_batch(0, 1, scratch_.data());  // not worth waking the pool
  pool_->run(batches(), [this](size_t item, unsigned worker) { see_item(item, worker); });
}

// With several threads, once a step in which the robots sensed is over, the next step's
// readings are found at once in the background, while the caller goes on (reads its
// frames, decides, acts): each robot's sense() waits for its own alone. A step that was
// not sensed starts none, so a world stepped without sensing does no sensing.
void Simulator::see_ahead() {
  if (!pool_ || sensed_at_ + 1 != steps_) return;
  list_unseen();
  if (to_see_.size() < 2) return;
  pool_->post(batches(), [this](size_t item, unsigned worker) { see_item(item, worker); });
}

// Waits for the readings found in the background, if any: before the world changes.
void Simulator::settle() const {
  if (pool_ && pool_->posted()) pool_->finish();
}

// Robot i's readings and fiducials of this step: found once a step (the world does not
// change between steps); with several threads, every robot's at once, at its first
// sense() of the step or in the background (see_ahead()). Waiting for robot i's there,
// this thread does the robots not yet taken.
void Simulator::see_this_step(size_t i) const {
  sensed_at_ = steps_;
  if (seen_this_step(i)) return;
  if (pool_ && pool_->posted() && pool_->help_until([&] { return seen_this_step(i); })) return;
  if (pool_) see_all();
  else see_from(i);
}

// Ranger `ranger` (the how-manyth of robot i's lasers and sonars) of robot i, whose
// beams see() has followed, into `out` (its storage reused).
void Simulator::scan_into(size_t i, const robot::SensorDescription& s, size_t ranger, robot::RangeScan& out) const {
  int n = robot::lay_out_scan(s, out);
  const RangerBeams& beams = ranger_beams_[i];
  const float* readings = &beams.readings[beams.first[ranger]];
  out.ranges.assign(readings, readings + n);
}

namespace {

constexpr int kSectors = 64;  // directions from a fiducial finder, for the robots that may hide a marker

static_assert((kSectors & (kSectors - 1)) == 0, "a power of two: sectors wrap by a mask");

int sector_of(double angle) {  // angle within a turn of [-pi, pi]: floor() of a positive number
  return static_cast<int>((angle + 3 * std::numbers::pi) * (kSectors / (2 * std::numbers::pi))) & (kSectors - 1);
}

}  // namespace

// Files the nearby robots by the directions from `at` in which they may cross a ray: the
// sectors their bounding circles cover (with a margin far wider than the approximate
// arc tangent's error); a robot the sensor is within crosses every direction. Robots
// wholly behind a field of view (`fov` about `ahead`) of at most half a turn are left out.
void Simulator::file_by_direction(Point2D at, double farthest, Point2D ahead, double fov, Scratch& scratch) const {
  constexpr double kMargin = 1e-3;
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  std::vector<uint32_t>& start = scratch.sector_start;
  std::vector<uint32_t>& robots = scratch.sector_robots;
  std::vector<Scratch::Span>& spans = scratch.sector_spans;
  start.assign(kSectors + 1, 0);
  spans.clear();
  for (size_t k = 0; k < nearby.size() && nearby[k].distance <= farthest; ++k) {
    size_t j = nearby[k].index;
    double vx = positions_[j].x - at.x, vy = positions_[j].y - at.y, d2 = vx * vx + vy * vy, r = robot_radius_[j];
    // Wholly behind a field of view of at most half a turn: it hides nothing in it.
    if (fov <= std::numbers::pi && vx * ahead.x + vy * ahead.y < -r - 1e-9) continue;
    int first = 0, more = kSectors - 1;
    double x2 = r * r / d2;  // (r / d)^2
    if (x2 < 0.25) {  // else near enough to cross (almost) any direction
      double x = std::sqrt(x2), half = x + x * x2 / 4 + kMargin;  // asin(r / d) <= x + x^3 / 4 for x <= 1 / 2
      double centre = approximate_atan2(vy, vx);
      first = sector_of(centre - half), more = sector_of(centre + half) - first;
      more &= kSectors - 1;
    }
    spans.push_back({static_cast<uint32_t>(k), first, more});
    for (int n = 0; n <= more; ++n) ++start[((first + n) & (kSectors - 1)) + 1];
  }
  for (int sector = 0; sector < kSectors; ++sector) start[sector + 1] += start[sector];
  robots.resize(start[kSectors]);
  std::vector<uint32_t>& fill = scratch.sector_fill;
  fill.assign(start.begin(), start.end() - 1);
  for (const Scratch::Span& span : spans)
    for (int n = 0; n <= span.more; ++n) robots[fill[(span.first + n) & (kSectors - 1)]++] = span.robot;
}

// Is a robot but `skip_robot` or an object but `skip_object` along the ray from `o` in
// direction `angle` nearer than `limit`? (The walls are the caller's to try.)
// Robots first, nearest first: those filed in that direction if `filed`
// (file_by_direction()), else every nearby one; then objects.
bool Simulator::occluded(Point2D o, double dx, double dy, double angle, double limit, double beyond, int skip_object,
                         int skip_robot, bool filed, const Scratch& scratch) const {
  if (limit <= 0) return false;
  auto hides = [&](const Nearby& near) {
    size_t j = near.index;
    if (static_cast<int>(j) == skip_robot) return false;
    if (!ray_near_circle(o, dx, dy, limit, positions_[j], robot_radius_[j])) return false;
    auto t = ray_hits_polygon(o, dx, dy, robot_shapes_[j]);
    return t && *t < limit;
  };
  const std::vector<Nearby>& nearby = scratch.nearby_robots;
  if (filed) {
    int sector = sector_of(angle);
    for (uint32_t n = scratch.sector_start[sector]; n < scratch.sector_start[sector + 1]; ++n) {
      const Nearby& near = nearby[scratch.sector_robots[n]];
      if (near.distance > limit + beyond) break;
      if (hides(near)) return true;
    }
  } else {
    for (size_t k = 0; k < nearby.size() && nearby[k].distance <= limit + beyond; ++k)
      if (hides(nearby[k])) return true;
  }
  for (size_t k = 0; k < world_.objects.size(); ++k) {
    if (static_cast<int>(k) == skip_object || !world_.objects[k].ranger_return) continue;
    if (!ray_near_circle(o, dx, dy, limit, {object_poses_[k].x, object_poses_[k].y}, object_radius_[k])) continue;
    for (const auto& shape : object_shapes_[k])
      if (auto t = ray_hits_polygon(o, dx, dy, shape); t && *t < limit) return true;
  }
  return false;
}

// A scan of this step (its point, its beams' directions, their ranges before noise and
// the robots they end on) from where a fiducial finder sees, with the bearing of its
// first beam and its beams per radian from there.
struct Simulator::ScanView {
  Point2D at;
  const double* dx = nullptr;
  const double* dy = nullptr;
  const double* seen = nullptr;
  const int32_t* robots = nullptr;
  size_t n = 0;
  double from = 0, per_radian = 0;
};

// The scan of robot i's lasers and sonars from `at` (where a fiducial finder sees from),
// of beams close enough together for hidden_in_scan(); n = 0 if none. see() has found
// this step's ranges.
Simulator::ScanView Simulator::scan_from(size_t i, Pose2D at) const {
  const RangerBeams& beams = ranger_beams_[i];
  ScanView view;
  if (beams.seen_robots.empty()) return view;
  size_t ranger = 0;
  for (const auto& s : world_.robots[i].description.sensors) {
    if (!is_ranger(s)) continue;
    size_t r = ranger++;
    if (s.samples < 2 || s.fov / (s.samples - 1) > std::numbers::pi / 4) continue;
    if (beams.sensor_at[r].x != at.x || beams.sensor_at[r].y != at.y) continue;
    size_t first = beams.first[r], n = static_cast<size_t>(s.samples);
    view = {{at.x, at.y}, &beams.dx[first], &beams.dy[first], &beams.seen[first], &beams.seen_robots[first], n};
    // From the beams themselves (bearing noise moves them): the cross products decide.
    view.from = approximate_atan2(view.dy[0], view.dx[0]);
    double spread = approximate_atan2(view.dy[n - 1], view.dx[n - 1]) - view.from;
    if (spread <= 0) spread += 2 * std::numbers::pi;
    view.per_radian = static_cast<double>(n - 1) / spread;
    return view;
  }
  return view;
}

// Is a marker in direction (ux, uy) (a unit vector, at arc tangent `angle`) from the
// scan's point hidden by a robot other than `target` nearer than `limit`, as the scan
// shows? Yes if the two beams either side of it both end on the same robot nearer than
// `limit`: its footprint is convex, so the segment between the two hits lies within it;
// the marker's ray crosses that segment, no farther away than the farther hit, so it has
// entered the footprint by then. Else it does not say (false): the exact test decides.
// occluded() would say the same: the margins are far wider than rounding.
bool Simulator::hidden_in_scan(const ScanView& scan, double ux, double uy, double angle, double limit,
                               int target) const {
  double bearing = angle - scan.from;
  if (bearing < 0) bearing += 2 * std::numbers::pi;
  double index = bearing * scan.per_radian;  // the beam before the ray, near enough
  if (!(index >= 0 && index < static_cast<double>(scan.n - 1))) return false;
  size_t k = static_cast<size_t>(index);
  const double ax = scan.dx[k], ay = scan.dy[k], bx = scan.dx[k + 1], by = scan.dy[k + 1];
  // The ray strictly between the two beams, which turn less than half a turn apart.
  constexpr double kMargin = 1e-9;
  if (ax * by - ay * bx <= kMargin || ax * uy - ay * ux <= kMargin || ux * by - uy * bx <= kMargin) return false;
  int32_t m = scan.robots[k];
  if (m < 0 || m != scan.robots[k + 1] || m == target || robot_orientation_[m] == 0) return false;
  // The scan's point outside the robot's circle, so outside its footprint: hits are entries.
  double cx = positions_[m].x - scan.at.x, cy = positions_[m].y - scan.at.y, r = robot_radius_[m];
  if (cx * cx + cy * cy <= r * r * (1 + kMargin)) return false;
  return std::max(scan.seen[k], scan.seen[k + 1]) < limit - kMargin * (1 + limit);
}

// What fiducial finder s of robot i sees, nearest first: markers within its range and
// field of view, not hidden by anything but the target itself 0.3 m or more before them.
// Found in two parts, so that a batch's rays to the markers are cast together between
// them: the markers a finder may see, and the rays to them, into the scratch (the walls
// along them are cast next); then, its detections (detect_markers()). find_nearby(i) and
// see(i) have been called.
void Simulator::aim_at_markers(size_t i, const robot::SensorDescription& s, Scratch& scratch) const {
  const Pose2D at = compose(bodies_[i].pose, s.mount);
  // From the robot's origin to the sensor, and on to any robot that could hide a marker.
  double beyond = std::hypot(s.mount.x, s.mount.y) + 1e-9 + largest_robot_radius_;
  // Within the field of view for sure, or surely not, by a dot product with the heading
  // (a margin far wider than rounding); the arc tangent decides the few in between.
  double hx = std::cos(at.yaw), hy = std::sin(at.yaw), edge = std::cos(std::min(s.fov / 2, std::numbers::pi));
  // A laser's scan from the finder's own point tells most markers a robot hides (in the
  // crowd of bench/, nine in ten of those a robot hides); the others are tried against
  // every nearby robot, or, once there have been more than a few, against those filed in
  // their direction (detect_markers()).
  ScanView scan = scan_from(i, at);
  // The walls are tried next, for all the markers the scan does not hide at once: the
  // rays walked together (RayCaster's lanes) rather than one by one; then the robots and
  // objects, for the markers the walls do not hide (in the crowd of bench/, a third of the
  // time in robots' tests was for markers behind walls).
  std::vector<double>& marker_dx = scratch.marker_dx;
  std::vector<double>& marker_dy = scratch.marker_dy;
  std::vector<double>& reach = scratch.marker_reach;
  std::vector<Scratch::Marker>& markers = scratch.markers;
  marker_dx.clear(), marker_dy.clear(), reach.clear(), markers.clear();
  auto consider = [&](Point2D target, int id, int skip_object, int skip_robot) {
    // The caller has passed over those without a marker and those surely behind.
    double dx = target.x - at.x, dy = target.y - at.y;
    double range = std::sqrt(dx * dx + dy * dy);
    if (range > s.range_max || range < 1e-9) return;
    double ahead = (dx * hx + dy * hy) / range;
    if (ahead < edge - 1e-6) return;
    double angle = approximate_atan2(dy, dx);
    if (ahead <= edge + 1e-6 && std::abs(normalize_angle(std::atan2(dy, dx) - at.yaw)) > s.fov / 2) return;
    double ux = dx / range, uy = dy / range, limit = range - 0.3;
    if (scan.n > 0 && hidden_in_scan(scan, ux, uy, angle, limit, skip_robot)) return;
    markers.push_back({target, id, range, angle, skip_object, skip_robot});
    marker_dx.push_back(ux), marker_dy.push_back(uy);
    reach.push_back(std::max(limit, 0.0));  // limit <= 0: nothing can hide it
  };
  // Surely behind a field of view of at most half a turn (a margin: a lattice puts robots
  // at exactly 90 degrees, where rounding decides, as the arc tangent does).
  auto behind = [&](Point2D target) {
    double dx = target.x - at.x, dy = target.y - at.y;
    return edge >= 0 && dx * hx + dy * hy < -1e-9 * (std::abs(dx) + std::abs(dy));
  };
  for (size_t k = 0; k < world_.objects.size(); ++k) {
    Point2D target{object_poses_[k].x, object_poses_[k].y};
    if (world_.objects[k].fiducial_return > 0 && !behind(target))
      consider(target, world_.objects[k].fiducial_return, static_cast<int>(k), -1);
  }
  // Robots without a marker (nothing to see: no square root for them), behind or surely
  // out of range (a margin far wider than rounding) are passed over here, in a tight
  // loop; consider() decides the rest.
  double reach2 = s.range_max * s.range_max * (1 + 1e-9);
  for (size_t j = 0; j < positions_.size(); ++j) {
    double dx = positions_[j].x - at.x, dy = positions_[j].y - at.y;
    if (marker_ids_[j] > 0 && j != i && !behind(positions_[j]) && dx * dx + dy * dy <= reach2)
      consider(positions_[j], marker_ids_[j], -1, static_cast<int>(j));
  }
  std::vector<double>& walls = scratch.marker_walls;
  walls.resize(reach.size());
  scratch.finder = {at, hx, hy, beyond};
  scratch.marker_rays = {at.x, at.y, marker_dx.data(), marker_dy.data(), reach.data(), walls.data(), reach.size()};
}

// Finder s's detections of the markers aim_at_markers() aimed at, into beams.detections,
// their rays' walls cast: those that neither walls nor robots nor objects hide.
void Simulator::detect_markers(size_t i, const robot::SensorDescription& s, Scratch& scratch,
                               RangerBeams& beams) const {
  LineVector<robot::FiducialDetection>& out = beams.detections;
  out.clear();
  const auto [at, hx, hy, beyond] = scratch.finder;
  // Markers tried against every nearby robot before those are filed by direction (filing
  // them costs as much as trying a dozen markers).
  constexpr int kFileAfter = 16;
  const std::vector<double>& marker_dx = scratch.marker_dx;
  const std::vector<double>& marker_dy = scratch.marker_dy;
  const std::vector<double>& reach = scratch.marker_reach;
  const std::vector<double>& walls = scratch.marker_walls;
  const std::vector<Scratch::Marker>& markers = scratch.markers;
  int tried = 0;
  bool filed = false;
  const Pose2D& robot_pose = bodies_[i].pose;
  const double id_range = s.id_range_max > 0 ? s.id_range_max : s.range_max;
  for (size_t k = 0; k < markers.size(); ++k) {
    if (walls[k] < reach[k]) continue;  // walked no farther than needed: a wall nearer than the limit hides it
    const Scratch::Marker& m = markers[k];
    if (!filed && ++tried > kFileAfter) {
      file_by_direction({at.x, at.y}, s.range_max + beyond, {hx, hy}, s.fov, scratch);
      filed = true;
    }
    if (occluded({at.x, at.y}, marker_dx[k], marker_dy[k], m.angle, reach[k], beyond, m.skip_object, m.skip_robot, filed,
                 scratch))
      continue;
    double rx = m.at.x - robot_pose.x, ry = m.at.y - robot_pose.y;
    out.push_back(
        {m.range <= id_range ? m.id : 0, std::hypot(rx, ry), normalize_angle(std::atan2(ry, rx) - robot_pose.yaw)});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.range < b.range; });
}

robot::SensorFrame Simulator::sense(size_t i) const {
  robot::SensorFrame f;
  sense_into(i, f);
  return f;
}

void Simulator::sense_into(size_t i, robot::SensorFrame& f) const {
  const Body& b = bodies_[i];
  f.time = time();
  f.odometry = b.odometry;
  f.true_pose.reset();
  if (world_.robots[i].ground_truth) f.true_pose = b.pose;
  f.velocity = b.velocity;
  f.bumpers = b.bumpers;
  f.stalled = b.stalled;
  const RangerBeams& beams = ranger_beams_[i];
  if (beams.rangers > 0 || beams.finders > 0) see_this_step(i);
  f.scans.resize(beams.rangers);
  size_t ranger = 0;
  for (const auto& s : world_.robots[i].description.sensors)
    if (is_ranger(s)) scan_into(i, s, ranger, f.scans[ranger]), ++ranger;
  if (beams.finders > 0) f.fiducials.assign(beams.detections.begin(), beams.detections.end());
  else f.fiducials.clear();
}

}  // namespace spbd::world
