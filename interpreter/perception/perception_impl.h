// Perception's insides, shared by perception.cpp and the Lua bridge that declares models.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "perception/lua_sandbox.h"
#include "perception/native_models.h"
#include "perception/signature.h"
#include "spbd/perception/perception.h"

namespace spbd::perception {

// An atom's hash, for the verdicts of one tick.
struct AtomHash {
  size_t operator()(const Atom& atom) const;
};

// A verdict, and the moment it holds for: the look() and the motion origin it was made in.
struct CachedVerdict {
  Verdict verdict;
  unsigned long look = 0;
  unsigned long origin = 0;
};

// What model "name" { ... } declared, checked.
struct Declaration {
  ModelInfo info;
  Signature signature;
};

class Perception::Impl {
 public:
  explicit Impl(const Options& options);
  void load_all();

  // From the Lua side: a model declared (or redeclared), a parameter tuned.
  void declared(Declaration d);
  void tuned(size_t i, const std::string& param, double value);
  std::optional<size_t> index_of(std::string_view name) const;

  void look(const robot::SensorFrame& frame, const Context& context);
  Verdict test(const Atom& atom);
  Observation observe();
  std::vector<Shape> draw(const Atom& atom, std::vector<ModelError>* errors);
  std::string describe(const Atom& atom, std::vector<ModelError>* errors);
  bool tune(std::string_view predicate, std::string_view param, double value);

  const std::vector<ModelInfo>& infos() const { return infos_; }
  const std::vector<ModelError>& errors() const { return errors_; }
  std::vector<std::string> take_printed() { return std::exchange(printed_, {}); }

 private:
  void set_up_native(size_t i);
  std::optional<ModelError> check(const Atom& atom, size_t i) const;
  std::optional<ModelError> push_lua_frame();
  Verdict evaluate(const Atom& atom);

  Options options_;
  LuaSandbox lua_;
  std::vector<ModelInfo> infos_;  // in the order first declared
  std::vector<Signature> signatures_;
  std::vector<std::unique_ptr<NativeModel>> natives_;
  std::vector<ModelError> errors_;
  std::vector<std::string> printed_;
  const robot::SensorFrame* frame_ = nullptr;
  const Context* context_ = nullptr;
  BeamDirections beams_;
  std::optional<Scene> scene_;
  bool lua_frame_ready_ = false;
  unsigned long lua_frame_origin_ = 0;  // context_->origin.changes() when the frame was pushed
  // Each atom is tested once a tick: guards and the break conditions of nested tasks
  // repeat atoms. A tuning or a new look() starts afresh; so does a new motion origin.
  unsigned long looks_ = 0;
  std::unordered_map<Atom, CachedVerdict, AtomHash> verdicts_;
};

}  // namespace spbd::perception
