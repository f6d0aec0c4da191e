// The statements of one worldfile as written: includes, defines, models, properties.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "spbd/world/worldfile.h"
#include "world/worldfile_report.h"

namespace spbd::world {

// Defines are not resolved here: worldfile_defines does that, as Stage does, at each use.

// A model (or block, sensor, window) as written: `type ( properties and models )`.
struct WfWrittenEntity {
  std::string type;
  std::string file;
  uint32_t offset = 0;  // of the type word
  std::vector<WfProperty> properties;
  std::vector<WfWrittenEntity> children;
};

// define NAME PARENT ( ... ): body.type is PARENT, body.offset where PARENT is written.
struct WfDefine {
  std::string name;
  uint32_t offset = 0;  // of NAME
  WfWrittenEntity body;
};

struct WfInclude {
  std::string path;     // as written, without the quotes
  uint32_t offset = 0;  // of the string
};

using WfStatement = std::variant<WfInclude, WfDefine, WfWrittenEntity, WfProperty>;

struct WfWrittenFile {
  std::string name;
  std::vector<WfStatement> statements;
};

// The most models may nest in one another, as written or as defines expand.
inline constexpr int kMaxWfNesting = 64;

// Parses one file's text (named by report.file()); every problem is reported, and what
// could be read is kept.
WfWrittenFile parse_worldfile(std::string_view text, WfFileReport& report);

// A property name as Stage writes it: "point[3]" -> {"point", 3}; "pose" -> {"pose", -1};
// "polygon[0].point[2]" (Stage 2) -> {"polygon[0].point", 2}. Empty if malformed.
std::optional<std::pair<std::string, int>> split_property_name(std::string_view word);

// The number a Stage number token stands for; empty if atof would not read it all.
std::optional<double> parse_wf_number(std::string_view text);

}  // namespace spbd::world
