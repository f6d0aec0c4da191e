// The touch editor's page, editor/*.{html,js,css}, built into the library by
// cmake/embed_files.cmake, so that `spbd studio` needs no files at run time.
#pragma once

#include <string_view>
#include <vector>

namespace spbd::studio {

struct EmbeddedFile {
  std::string_view path;  // "editor/studio.js"
  std::string_view text;
};

// Every file of editor/ the page loads, sorted by path.
std::vector<EmbeddedFile> editor_files();

}  // namespace spbd::studio
