// Perception: predicate models that turn what the robot senses into predicates.
//
// A model (stdlib/models/*.lua, and the user's own Lua files) can observe (list the
// atoms that hold now, with measured values), test (does this atom hold now, within the
// model's tolerance), achieve (which command makes it true) and draw (shapes for the
// editor's overlay). Models run in a sandbox with an instruction budget and a memory
// cap; the standard ones also have a native twin, which gives the same answers faster.
//
// Use: create() once; then, each tick, look() at the latest frame, and test(), observe()
// or draw() as often as needed. Numbers are in SI units (metres, radians) throughout.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/robot/robot.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::perception {

// An argument of an atom: a number (metres, radians), a word ("front", "center",
// "near", an object's name, "robot"), or '_' (any).
struct Arg {
  enum class Kind { Number, Word, Any };
  Kind kind = Kind::Any;
  double number = 0;
  std::string word;

  static Arg of(double number) { return {Kind::Number, number, {}}; }
  static Arg of(std::string word) { return {Kind::Word, 0, std::move(word)}; }
  static Arg any() { return {}; }
  bool operator==(const Arg&) const = default;
};

// A predicate applied to arguments: at(1, 0), near(robot, _).
struct Atom {
  std::string predicate;
  std::vector<Arg> args;
  bool operator==(const Atom&) const = default;
};

// A thing of the world that a model may name: a target, an intruder, a landmark.
struct WorldObject {
  std::string name;
  int fiducial_id = 0;                 // the fiducial it carries; 0 for none
  std::optional<robot::Point2D> where; // where it is now, when the world knows it
};

// Where the current motor state began and how far the robot has turned since: what the
// relative predicates (movedBy, turnedBy) measure from. begin() when a motor state
// begins, follow() with every frame after it.
class MotionOrigin {
 public:
  void begin(const robot::Pose2D& pose);
  void follow(const robot::Pose2D& pose);
  const robot::Pose2D& start() const { return start_; }
  double turned() const { return turned_; }  // signed, radians, unwrapped
  // Counts begin() and follow() calls: what Perception has seen of the origin is stale
  // when this has moved on (a motor state may begin between two tests of one tick).
  unsigned long changes() const { return changes_; }

 private:
  robot::Pose2D start_;
  double last_yaw_ = 0;
  double turned_ = 0;
  unsigned long changes_ = 0;
};

// What a model knows beyond the frame.
struct Context {
  const robot::RobotDescription* robot = nullptr;  // its footprint sets each side's reach
  std::vector<WorldObject> objects;
  MotionOrigin origin;
  const world::OccupancyGrid* map = nullptr;       // the room's map, when there is one
};

// The pose models use: the true (or tracked) pose when the robot knows it, else odometry.
robot::Pose2D best_pose(const robot::SensorFrame& frame);

// A shape for the editor's overlay, in world coordinates (metres, radians).
struct Shape {
  enum class Kind { Circle, Segment, Sector, Label };
  Kind kind = Kind::Circle;
  double x = 0, y = 0;          // centre (circle, sector), start (segment), anchor (label)
  double x2 = 0, y2 = 0;        // segment: end
  double radius = 0;            // circle, sector
  double from = 0, to = 0;      // sector: counter-clockwise from `from` to `to`
  std::string text;             // label
};

// A model that failed: raised an error, ran out of its budget, or answered nonsense.
// `file` and `line` are the Lua code's (the user's file, or stdlib/models/...).
struct ModelError {
  std::string predicate;  // the model's name, when the error is in one
  std::string file;
  int line = 0;
  std::string message;
  // "file:line: error: in the model of P: message" (Lua reports no columns).
  std::string text() const;
};

// The answer of test(): whether the atom holds; a failing model's atom does not hold.
struct Verdict {
  bool holds = false;
  std::optional<ModelError> error;
};

struct Observation {
  std::vector<Atom> atoms;          // model by model, in the order the models were declared
  std::vector<ModelError> errors;   // the models that failed (their atoms are missing)
};

// A predicate model as declared.
struct ModelInfo {
  std::string name;
  std::string signature;               // "near(who: object, what: object)"
  std::optional<std::string> achieve;  // the command that makes it true: "goto", ...
  std::string file;                    // where it was declared
  int line = 0;
  bool native = false;                 // answered by the native twin
  std::map<std::string, double> params;
};

struct Limits {
  long instructions = 2'000'000;              // Lua VM instructions per evaluation
  size_t evaluation_memory = size_t{16} << 20; // bytes one evaluation may allocate
  size_t total_memory = size_t{256} << 20;     // bytes the whole Lua state may hold
};

struct Options {
  // The user's Lua files, run after the standard models, in order: each may tune
  // parameters (tune("at", { tolerance = 0.05 })), redefine a model or add new ones.
  std::vector<std::string> model_files;
  // Answer the standard models natively where their Lua is the standard one.
  bool native = true;
  Limits limits;
};

class Perception {
 public:
  // Loads the standard models and the user's files. Errors in them (with file and
  // line) are returned instead, and no Perception.
  struct Created;
  static Created create(const Options& options = {});
  ~Perception();
  Perception(Perception&&) noexcept;
  Perception& operator=(Perception&&) noexcept;

  const std::vector<ModelInfo>& models() const;
  const ModelInfo* find(std::string_view predicate) const;
  // Every model's signature, one a line, in stdlib/predicates.txt's format, so that
  // programs may use the predicates a user added (program::Catalog::parse).
  std::string catalog_text() const;

  // The frame and context that test(), observe() and draw() answer for, until the next
  // look(). The context must outlive those calls.
  void look(const robot::SensorFrame& frame, const Context& context);
  Verdict test(const Atom& atom);
  Observation observe();
  std::vector<Shape> draw(const Atom& atom, std::vector<ModelError>* errors = nullptr);
  // The atom as a sentence for a person, from its model's describe() ("moved 1.45 m",
  // "sees the target on the left"); "" when the model gives none. Needs no look().
  std::string describe(const Atom& atom, std::vector<ModelError>* errors = nullptr);
  // The command that achieves the predicate, if any.
  std::optional<std::string> achieve(std::string_view predicate) const;

  // Changes a parameter at run time (the editor's sliders); false if there is no such.
  bool tune(std::string_view predicate, std::string_view param, double value);

  // What Lua code printed (print() in a model), oldest first; cleared on reading.
  std::vector<std::string> take_printed();

  class Impl;

 private:
  explicit Perception(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct Perception::Created {
  std::optional<Perception> perception;
  std::vector<ModelError> errors;
};

// An atom as the .task language writes it, angles in degrees: "at(1.02, -0.01)",
// "orientation(90)". Numbers keep at most `decimals` places, without trailing zeros.
std::string to_text(const Atom& atom, const ModelInfo* model, int decimals = 2);

}  // namespace spbd::perception
