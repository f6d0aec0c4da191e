// A* over a lattice of poses, with a point's way to the goal as its heuristic, then the
// lattice's path shortened in the order the robot drives it.
#include "control/pose_lattice.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "control/geometry.h"

namespace spbd::control {
namespace {

// The sixteen moves, in order round the circle: a heading is the direction of its move.
constexpr int kHeadings = 16;
constexpr int kMoveX[kHeadings] = {1, 2, 1, 1, 0, -1, -1, -2, -1, -2, -1, -1, 0, 1, 1, 2};
constexpr int kMoveY[kHeadings] = {0, 1, 1, 2, 1, 2, 1, 1, 0, -1, -1, -2, -1, -2, -1, -1};
// What a turn to the next heading costs, in metres of driving: enough that of two ways
// of one length the one with fewer corners is taken, too little to make a way longer.
constexpr double kTurnCost = 0.01;
constexpr double kCandidates = 1.5;  // lattice spacings about the start and the goal joined to them
constexpr size_t kMostPoints = 4'000'000;  // lattice points (the box is too big for the lattice beyond)
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

double heading_of(int k) { return std::atan2(kMoveY[k], kMoveX[k]); }

// Where the lattice lies: a box of points over the corridor, grown by `reach`, on the map.
class Box {
 public:
  // One of its points is `start`.
  Box(const world::OccupancyGrid& g, Point2D start, const std::vector<Point2D>& corridor, double spacing, double reach)
      : spacing_(spacing) {
    double lo_x = start.x, lo_y = start.y, hi_x = start.x, hi_y = start.y;
    for (Point2D p : corridor) lo_x = std::min(lo_x, p.x), lo_y = std::min(lo_y, p.y), hi_x = std::max(hi_x, p.x), hi_y = std::max(hi_y, p.y);
    double map_x1 = g.origin_x() + g.width() * g.resolution(), map_y1 = g.origin_y() + g.height() * g.resolution();
    x0_ = start.x - std::floor((start.x - std::max(g.origin_x(), lo_x - reach)) / spacing) * spacing;
    y0_ = start.y - std::floor((start.y - std::max(g.origin_y(), lo_y - reach)) / spacing) * spacing;
    nx_ = std::max(0, static_cast<int>((std::min(map_x1, hi_x + reach) - x0_) / spacing) + 1);
    ny_ = std::max(0, static_cast<int>((std::min(map_y1, hi_y + reach) - y0_) / spacing) + 1);
  }
  uint32_t nearest(Point2D p) const {
    return point_index(static_cast<int>(std::lround((p.x - x0_) / spacing_)), static_cast<int>(std::lround((p.y - y0_) / spacing_)));
  }
  size_t points() const { return static_cast<size_t>(nx_) * static_cast<size_t>(ny_); }
  bool holds(int x, int y) const { return x >= 0 && y >= 0 && x < nx_ && y < ny_; }
  uint32_t point_index(int x, int y) const { return static_cast<uint32_t>(y * nx_ + x); }
  Point2D point(uint32_t i) const { return {x0_ + (i % static_cast<uint32_t>(nx_)) * spacing_, y0_ + (i / static_cast<uint32_t>(nx_)) * spacing_}; }
  int x_of(uint32_t i) const { return static_cast<int>(i % static_cast<uint32_t>(nx_)); }
  int y_of(uint32_t i) const { return static_cast<int>(i / static_cast<uint32_t>(nx_)); }
  // The lattice points within `within` of p.
  std::vector<uint32_t> near(Point2D p, double within) const {
    std::vector<uint32_t> out;
    int x_lo = static_cast<int>(std::floor((p.x - within - x0_) / spacing_)), x_hi = static_cast<int>(std::ceil((p.x + within - x0_) / spacing_));
    int y_lo = static_cast<int>(std::floor((p.y - within - y0_) / spacing_)), y_hi = static_cast<int>(std::ceil((p.y + within - y0_) / spacing_));
    for (int y = y_lo; y <= y_hi; ++y)
      for (int x = x_lo; x <= x_hi; ++x)
        if (holds(x, y) && distance(point(point_index(x, y)), p) <= within) out.push_back(point_index(x, y));
    return out;
  }
  double spacing() const { return spacing_; }

 private:
  double spacing_, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
};

// The length of the way to the goal for a point that need only keep its inscribed circle
// clear (nearly a lower bound of the robot's way): Dijkstra from the lattice points about
// the goal, to the eight neighbours of each (a knight's move of the lattice costs 8 %
// more so, which the weighted search does not mind), until it has gone a little past the
// start. Points it did not reach are taken to be `limit` away. Lengths are counted in
// whole units, 70 to a spacing and 99 to a diagonal (within 0.005 % of its length), so
// the points wait in a ring of buckets, one per length (Dial's), not in a heap.
class WayToGoal {
 public:
  WayToGoal(const Box& box, const PoseSpace& space, Point2D to, Point2D from)
      : unit_(box.spacing() / kStraight), way_(box.points(), kFar) {
    const ClearanceMap& map = space.map();
    double understated = map.grid().resolution() * std::numbers::sqrt2;
    double inscribed = space.footprint().inscribed();
    auto might_fit = [&](uint32_t i) { return map.clearance(box.point(i)) + understated >= inscribed; };
    std::vector<uint32_t> ring[kRing];
    size_t waiting = 0;
    auto wait = [&](uint32_t i, uint32_t way) { way_[i] = way, ring[way % kRing].push_back(i), ++waiting; };
    for (uint32_t i : box.near(to, kCandidates * box.spacing()))
      if (might_fit(i)) wait(i, static_cast<uint32_t>(std::lround(distance(box.point(i), to) / unit_)));
    std::vector<uint32_t> start_points = box.near(from, kCandidates * box.spacing());
    const uint32_t step[2] = {kStraight, kDiagonal};
    for (uint32_t d = 0; waiting > 0 && d <= limit_; ++d) {
      std::vector<uint32_t>& now = ring[d % kRing];
      for (uint32_t i : now) {  // every step is longer than 0: nothing joins this bucket meanwhile
        --waiting;
        if (way_[i] != d) continue;  // reached more cheaply since
        if (limit_ == kFar && std::find(start_points.begin(), start_points.end(), i) != start_points.end())
          limit_ = d + static_cast<uint32_t>(kBeyond / unit_);
        for (int k = 0; k < 8; ++k) {
          int x = box.x_of(i) + kNeighbourX[k], y = box.y_of(i) + kNeighbourY[k];
          if (!box.holds(x, y)) continue;
          uint32_t j = box.point_index(x, y);
          uint32_t next = d + step[k % 2];
          if (next >= way_[j]) continue;
          if (way_[j] == kFar && !might_fit(j)) {
            way_[j] = kBlocked;  // looked at once
            continue;
          }
          if (way_[j] != kBlocked) wait(j, next);
        }
      }
      now.clear();
    }
  }
  double operator()(uint32_t point) const { return unit_ * (way_[point] >= kBlocked ? limit_ : std::min(way_[point], limit_)); }
  bool reached_start() const { return limit_ != kFar; }

 private:
  static constexpr uint32_t kStraight = 70, kDiagonal = 99;
  static constexpr size_t kRing = 256;  // more lengths than lie between the nearest waiting and the farthest
  static constexpr uint32_t kFar = std::numeric_limits<uint32_t>::max();
  static constexpr uint32_t kBlocked = kFar - 1;  // no place for the point
  static constexpr double kBeyond = 2.0;  // metres past the start's way: the detours the footprint may need
  static constexpr int kNeighbourX[8] = {1, 1, 0, -1, -1, -1, 0, 1}, kNeighbourY[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  double unit_;  // metres
  std::vector<uint32_t> way_;
  uint32_t limit_ = kFar;
};

// One corner of a path: where the robot turns, and the heading it turns by when turning
// the shorter way to the next leg is blocked there (NaN: none needed).
struct Corner {
  Point2D at;
  double via = std::numeric_limits<double>::quiet_NaN();
};

// The A* itself, over states (point, heading) numbered point * 16 + heading, with two
// more: the start (one of the lattice's points, but at its own heading) and the goal
// (off the lattice's points).
class Search {
 public:
  Search(const PoseSpace& space, const Box& box, const WayToGoal& way, Pose2D from, Point2D to, std::optional<double> heading,
         const LatticeOptions& options)
      : space_(space), box_(box), way_(way), from_(from), to_(to), heading_(heading), options_(options),
        start_point_(box.nearest(position(from))), fits_(box.points() * kHeadings, kUnknown) {}

  // The corners from the start to the goal (both included); empty when there is no way.
  std::vector<Corner> run(unsigned& expansions) {
    for (auto [state, cost] : from_start()) relax(kStart, state, cost);
    while (!open_.empty() && expansions < options_.max_expansions) {
      auto [f, deeper, state] = open_.top();
      open_.pop();
      if (state == kGoal) return corners();
      const Node& node = nodes_.at(state);
      if (-deeper > node.g + 1e-9) continue;  // reached more cheaply since
      ++expansions;
      expand(state);
    }
    return {};
  }

 private:
  static constexpr uint32_t kStart = kNone - 2, kGoal = kNone - 1;
  static constexpr uint8_t kUnknown = 0, kFits = 1, kBlocked = 2;
  struct Node {
    double g;
    uint32_t parent;
  };

  Point2D point_of(uint32_t state) const { return box_.point(state / kHeadings); }
  int heading_index(uint32_t state) const { return static_cast<int>(state % kHeadings); }
  Pose2D pose_of(uint32_t state) const {
    Point2D p = point_of(state);
    return {p.x, p.y, heading_of(heading_index(state))};
  }
  double estimate(uint32_t state) const { return state == kGoal ? 0 : options_.weight * way_(state / kHeadings); }
  bool fits(uint32_t state) {
    uint8_t& known = fits_[state];
    if (known == kUnknown) known = space_.fits(pose_of(state)) ? kFits : kBlocked;
    return known == kFits;
  }
  bool turn_fits(Point2D at, double from, double to) const { return space_.turn_fits_within(at, options_.slack, from, to); }

  void relax(uint32_t from, uint32_t to, double cost) {
    double g = (from == kStart ? 0 : nodes_.at(from).g) + cost;
    auto [it, added] = nodes_.try_emplace(to, Node{g, from});
    if (!added && g >= it->second.g) return;
    it->second = {g, from};
    open_.push({g + estimate(to), -g, to});
  }

  // The lattice's poses at the robot's start (one of its points) that the robot turns
  // to there, exactly and the shorter way. The lattice turns no further there: a path's
  // first turn is the start's own.
  std::vector<std::pair<uint32_t, double>> from_start() {
    std::vector<std::pair<uint32_t, double>> out;
    Point2D at = position(from_);
    for (int k = 0; k < kHeadings; ++k) {
      uint32_t state = start_point_ * kHeadings + static_cast<uint32_t>(k);
      if (fits(state) && space_.turn_fits(at, from_.yaw, heading_of(k))) out.push_back({state, turn_cost(from_.yaw, heading_of(k))});
    }
    return out;
  }

  static double turn_cost(double from, double to) { return kTurnCost * std::abs(wrap_angle(to - from)) / (std::numbers::pi / 8); }

  void expand(uint32_t state) {
    Point2D at = point_of(state);
    int k = heading_index(state);
    uint32_t point = state / kHeadings;
    for (int turn : {1, kHeadings - 1}) {
      if (point == start_point_) break;
      int next = (k + turn) % kHeadings;
      uint32_t to = point * kHeadings + static_cast<uint32_t>(next);
      if (fits(to) && turn_fits(at, heading_of(k), heading_of(next))) relax(state, to, turn_cost(heading_of(k), heading_of(next)));
    }
    int x = box_.x_of(point) + kMoveX[k], y = box_.y_of(point) + kMoveY[k];
    if (box_.holds(x, y)) {
      uint32_t to = box_.point_index(x, y) * kHeadings + static_cast<uint32_t>(k);
      if (fits(to) && space_.drive_fits(at, point_of(to), heading_of(k))) relax(state, to, distance(at, point_of(to)));
    }
    if (distance(at, to_) <= kCandidates * box_.spacing()) {
      if (std::optional<double> cost = to_goal(at, heading_of(k))) relax(state, kGoal, *cost);
    }
  }

  // From a lattice pose near the goal: turn to face it, drive to it, turn to the heading
  // asked for.
  std::optional<double> to_goal(Point2D at, double heading) const {
    double length = distance(at, to_);
    double facing = length < 1e-9 ? heading : std::atan2(to_.y - at.y, to_.x - at.x);
    if (!turn_fits(at, heading, facing) || !space_.drive_fits(at, to_, facing)) return std::nullopt;
    if (heading_ && !turn_fits(to_, facing, *heading_)) return std::nullopt;
    return length + turn_cost(heading, facing) + (heading_ ? turn_cost(facing, *heading_) : 0);
  }

  // The states from the start to the goal, as corners: each place where the robot turns,
  // with the heading halfway through the turns it made there when they came to more than
  // a half turn (the way round it took, which is not the shorter one).
  std::vector<Corner> corners() const {
    std::vector<uint32_t> states;
    for (uint32_t s = nodes_.at(kGoal).parent; s != kStart; s = nodes_.at(s).parent) states.push_back(s);
    std::reverse(states.begin(), states.end());
    std::vector<Corner> out;
    Point2D at = position(from_);  // the start is where the first state is
    double in = from_.yaw, turned = wrap_angle(heading_of(heading_index(states.front())) - in);
    auto leave = [&](double heading) {
      if (out.empty() || std::abs(turned) > 1e-9) {
        Corner c{at};
        if (std::abs(turned) > std::numbers::pi - 1e-9) c.via = wrap_angle(in + turned / 2);
        out.push_back(c);
      }
      in = heading, turned = 0;
    };
    for (size_t i = 0; i + 1 < states.size(); ++i) {
      double now = heading_of(heading_index(states[i])), next = heading_of(heading_index(states[i + 1]));
      Point2D then = point_of(states[i + 1]);
      if (states[i + 1] / kHeadings == states[i] / kHeadings) {
        turned += wrap_angle(next - now);
      } else {
        leave(now);
        at = then;
      }
    }
    double last = heading_of(heading_index(states.back()));
    double facing = distance(at, to_) < 1e-9 ? last : std::atan2(to_.y - at.y, to_.x - at.x);
    turned += wrap_angle(facing - last);
    leave(facing);
    out.push_back({to_});
    return out;
  }

  const PoseSpace& space_;
  const Box& box_;
  const WayToGoal& way_;
  Pose2D from_;
  Point2D to_;
  std::optional<double> heading_;
  const LatticeOptions& options_;
  uint32_t start_point_;
  std::vector<uint8_t> fits_;
  std::unordered_map<uint32_t, Node> nodes_;
  // f, then the deeper first (less -g), then the state: ties always broken the same way.
  using Entry = std::tuple<double, double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
};

// The corners shortened in the robot's order: from each, straight on to the farthest
// later one that it can turn toward, drive to, and turn at onto the leg after it (or to
// the heading asked for, at the goal). The lattice's own next corner always serves, so
// the path never gets worse.
class InOrder {
 public:
  InOrder(const PoseSpace& space, Pose2D from, std::optional<double> heading, double slack)
      : space_(space), from_(from), heading_(heading), slack_(slack) {}

  std::vector<Corner> shorten(const std::vector<Corner>& corners) const {
    std::vector<Corner> out{corners.front()};
    double in = from_.yaw;
    for (size_t i = 0; i + 1 < corners.size();) {
      size_t j = corners.size() - 1;
      for (; j > i + 1; --j)
        if (leg_serves(corners, i, j, in)) break;
      Point2D a = corners[i].at, b = corners[j].at;
      double facing = std::atan2(b.y - a.y, b.x - a.x);
      Corner kept = corners[j];
      if (j + 1 < corners.size() && !turns_short(b, facing, out_of(corners, j))) kept.via = corners[j].via;
      else kept.via = std::numeric_limits<double>::quiet_NaN();
      out.push_back(kept);
      in = facing, i = j;
    }
    return out;
  }

 private:
  static double out_of(const std::vector<Corner>& corners, size_t j) {
    Point2D a = corners[j].at, b = corners[j + 1].at;
    return std::atan2(b.y - a.y, b.x - a.x);
  }
  bool turns_short(Point2D at, double from, double to) const { return space_.turn_fits_within(at, slack_, from, to); }
  bool turns_at(const Corner& c, double from, double to) const {
    if (turns_short(c.at, from, to)) return true;
    return !std::isnan(c.via) && turns_short(c.at, from, c.via) && turns_short(c.at, c.via, to);
  }
  bool leg_serves(const std::vector<Corner>& corners, size_t i, size_t j, double in) const {
    Point2D a = corners[i].at, b = corners[j].at;
    double facing = std::atan2(b.y - a.y, b.x - a.x);
    bool turn = i == 0 ? space_.turn_fits(a, in, facing) : turns_short(a, in, facing);
    if (!turn) return false;
    if (j + 1 < corners.size()) {
      if (!turns_at(corners[j], facing, out_of(corners, j))) return false;
    } else if (heading_ && !turns_short(b, facing, *heading_)) {
      return false;
    }
    return space_.drive_fits(a, b, facing);
  }

  const PoseSpace& space_;
  Pose2D from_;
  std::optional<double> heading_;
  double slack_;
};

}  // namespace

SearchResult search_lattice(const PoseSpace& space, Pose2D from, Point2D to, std::optional<double> heading,
                            const std::vector<Point2D>& corridor, const LatticeOptions& options) {
  SearchResult result;
  LatticeOptions used = options;
  used.spacing = std::max(options.spacing, space.map().grid().resolution());
  Box box(space.map().grid(), position(from), corridor.empty() ? std::vector<Point2D>{to} : corridor, used.spacing, used.reach);
  if (box.points() == 0 || box.points() > kMostPoints) return result;
  WayToGoal way(box, space, to, position(from));
  if (!way.reached_start()) return result;
  std::vector<Corner> corners = Search(space, box, way, from, to, heading, used).run(result.iterations);
  if (!corners.empty()) corners = InOrder(space, from, heading, used.slack).shorten(corners);
  if (corners.empty()) return result;
  for (size_t i = 0; i < corners.size(); ++i) {
    double yaw = i == 0 ? from.yaw : (heading && i + 1 == corners.size() ? *heading : corners[i].via);
    if (std::isnan(yaw)) {
      Point2D a = corners[i - 1].at, b = corners[i].at;
      yaw = std::atan2(b.y - a.y, b.x - a.x);  // the heading it arrives with
    }
    result.poses.push_back({corners[i].at.x, corners[i].at.y, yaw});
    result.path.push_back(corners[i].at);
  }
  return result;
}

}  // namespace spbd::control
