// Stage worldfiles read into a tree of models with their properties, defines resolved.
// (The syntax of Stage's worldfile.cc: include, define NAME PARENT ( ... ), nested
// models, [ ... ] tuples, indexed properties such as point[3], # comments, strings.)
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/world/world_diagnostic.h"

namespace spbd::world {

struct WfValue {
  enum class Kind { Number, String, Word };
  Kind kind = Kind::Number;
  double number = 0;  // Number
  std::string text;   // as written (String: without the quotes)
  std::string file;
  uint32_t offset = 0;
};

struct WfProperty {
  std::string name;                  // "pose", "point"
  int index = -1;                    // point[3] -> 3; -1 when not indexed
  std::vector<WfValue> values;       // one value, or the elements of a [ ... ] tuple
  bool tuple = false;                // written as [ ... ]
  std::string file;                  // where it was written (a define's file, if inherited)
  uint32_t offset = 0;
};

struct WfEntity {
  std::string type;                  // as written: "pioneer2dx"
  // The chain of defines down to a type Stage builds in: {"pioneer2dx", "pioneer_base",
  // "position"}. lineage.back() is the built-in type ("model", "position", "ranger", ...).
  std::vector<std::string> lineage;
  // Own properties first, then those inherited from each define of the lineage in turn;
  // find() returns the first, so an instance's own value overrides its define's.
  std::vector<WfProperty> properties;
  // Nested models: those inherited from the defines first, then the instance's own.
  std::vector<WfEntity> children;
  std::string file;
  uint32_t offset = 0;

  const std::string& base() const { return lineage.back(); }
  bool is_a(std::string_view type_name) const;  // anywhere in the lineage
  const WfProperty* find(std::string_view name, int index = -1) const;
};

struct Worldfile {
  std::string path;
  std::vector<WfProperty> globals;   // top-level properties: resolution, interval_sim, ...
  std::vector<WfEntity> models;      // top-level models and sections (window, floorplan, ...)
  std::vector<std::string> files;    // the file and every file it included, in order read
  const WfProperty* global(std::string_view name) const;

  // The main file's folder (read_worldfile_text: the folder given); dump() shows paths
  // relative to it.
  std::string folder;
  // Where each file's lines start (byte offsets), for line_of().
  std::map<std::string, std::vector<uint32_t>> line_starts;
  // The 1-based line of a byte offset in one of `files`; 0 for a file not read.
  uint32_t line_of(const std::string& file, uint32_t offset) const;
};

// Reads a worldfile and its includes (relative to the including file's folder).
// Syntax errors, missing includes, include cycles and unknown defines are diagnostics
// with file:line:col; what could be read is returned all the same.
Worldfile read_worldfile(const std::string& path, WorldDiagnostics& diagnostics);

// The same from text (includes are read from `folder`), for tests.
Worldfile read_worldfile_text(const std::string& name, std::string text, const std::string& folder,
                              WorldDiagnostics& diagnostics);

// An indented, stable dump of the resolved tree, for golden tests.
std::string dump(const Worldfile& world);

}  // namespace spbd::world
