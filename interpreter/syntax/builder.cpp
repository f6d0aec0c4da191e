// The tree builder: a node's children are moved from the stack into one shared array.
#include "syntax/builder.h"

namespace spbd::syntax {

void TreeBuilder::finish(uint32_t end_token) {
  Open o = open_.back();
  open_.pop_back();
  uint32_t index = static_cast<uint32_t>(nodes_.size());
  uint32_t count = static_cast<uint32_t>(stack_.size() - o.stack_begin);
  nodes_.push_back({o.kind, index, static_cast<uint32_t>(children_.size()), count, o.first_token,
                    end_token});
  for (uint32_t i = o.stack_begin; i < stack_.size(); ++i) {
    Element e = stack_[i];
    if (e.is_node()) nodes_[e.index()].parent = index;
    children_.push_back(e);
  }
  stack_.resize(o.stack_begin);
  stack_.push_back({index | Element::kNodeBit});
}

SyntaxTree TreeBuilder::build(std::string text, std::vector<Token> tokens) {
  uint32_t root = stack_.back().index();
  return SyntaxTree(std::move(text), std::move(tokens), std::move(nodes_), std::move(children_),
                    root);
}

}  // namespace spbd::syntax
