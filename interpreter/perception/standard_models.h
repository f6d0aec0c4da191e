// The standard predicate models, stdlib/models/*.lua, built into the library by
// cmake/embed_files.cmake so that spbd needs no files at run time.
#pragma once

#include <string_view>
#include <vector>

namespace spbd::perception {

struct EmbeddedFile {
  std::string_view path;  // "stdlib/models/at.lua": what diagnostics name
  std::string_view text;
};

// Every file of stdlib/models/, sorted by path.
std::vector<EmbeddedFile> standard_models();

}  // namespace spbd::perception
