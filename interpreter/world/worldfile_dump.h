// How dump() and messages name a world's files: relative to the main file's folder.
#pragma once

#include <string>

#include "spbd/world/worldfile.h"

namespace spbd::world {

// `file` relative to world.folder ("pioneer.inc", "../lib/x.inc"); as it is when the folder
// is "" or the two cannot be related (one absolute, the other not).
std::string relative_name(const Worldfile& world, const std::string& file);

}  // namespace spbd::world
