// Defines resolved as Stage resolves them: at each use, with the defines read so far.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/world/worldfile.h"
#include "world/worldfile_parser.h"
#include "world/worldfile_report.h"

namespace spbd::world {

// What Stage builds a type into: a model, a block or a ranger's sensor (loaded by the model
// around them), or a section such as the GUI's window (not a model at all).
enum class WfKind { Model, Block, Sensor, Section };

// Stage's own types (Stage 4, and older ones such as laser); empty for any other word.
std::optional<WfKind> builtin_kind(std::string_view type);

// A define's properties and nested models are copied into every model made from it; the
// model's own properties come first, so that the first found is the one that counts.
class WfDefines {
 public:
  static constexpr size_t kMaxChain = 64;       // defines between a type and its built-in one
  static constexpr size_t kMaxModels = 100000;  // in one world, defines expanded

  // `where` names a place ("file:line") for messages; `all` holds every define of the
  // world, later ones too, to tell a define used too early from a misspelt type.
  WfDefines(WfReport& report, std::function<std::string(const std::string&, uint32_t)> where,
            std::map<std::string, const WfDefine*> all);

  // Makes `define` usable from here on; Stage keeps the first define of a name.
  void add(const WfDefine& define);
  // A top-level model, section (or misplaced block or sensor), its defines resolved.
  std::optional<WfEntity> instantiate(const WfWrittenEntity& written);

 private:
  struct Chain {
    std::vector<std::string> lineage;
    std::vector<const WfDefine*> defines;  // lineage[i]'s define is defines[i]
  };
  struct Around {  // the model a model is built inside
    std::string_view type, base;
    WfKind kind;
  };

  std::optional<Chain> chain_of(const WfWrittenEntity& written);
  void unknown_type(const WfWrittenEntity& written, const Chain& chain);
  bool placed_well(const WfWrittenEntity& written, WfKind kind, std::string_view base, const Around* around);
  bool expands_forever(const WfWrittenEntity& written, const Chain& chain);
  std::optional<WfEntity> build(const WfWrittenEntity& written, const Around* around, int depth);
  void build_children(WfEntity& entity, WfKind kind, const Chain& chain, const WfWrittenEntity& written,
                      int depth);
  void error(const std::string& file, uint32_t offset, const std::string& message) {
    report_.error(file, offset, message);
  }

  WfReport& report_;
  std::function<std::string(const std::string&, uint32_t)> where_;
  std::map<std::string, const WfDefine*> all_;
  std::map<std::string, const WfDefine*, std::less<>> visible_;
  std::set<const WfDefine*> cyclic_;        // reported where defined
  std::vector<const WfDefine*> expanding_;  // defines whose models are being built
  size_t models_ = 0;
};

}  // namespace spbd::world
