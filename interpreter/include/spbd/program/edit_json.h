// The JSON form of the edits (spbd/syntax/edit.h): what the touch editor sends, and what
// `spbd edit --undo-file` writes. One object per edit, its keys named as Edit's fields:
//   {"op": "choose", "task": "demo_1", "step": "3", "atom": "at(1.02, 0.00)"}
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "spbd/syntax/edit.h"

namespace spbd::program {

// The edit as one JSON object, with only the keys its operation uses.
std::string edit_to_json(const syntax::Edit& edit);

struct EditFromJson {
  std::optional<syntax::Edit> edit;
  std::string error;  // malformed JSON, an unknown op, a missing or mistyped key
};
EditFromJson edit_from_json(std::string_view json);

}  // namespace spbd::program
