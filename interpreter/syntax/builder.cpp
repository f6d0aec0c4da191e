// The tree builder: a node's children are moved from the stack into one shared array.
#include "syntax/builder.h"

namespace spbd::syntax {

TreeBuilder::TreeBuilder(size_t tokens) {
  // Each token is a child, and so is each node but the root; there are fewer nodes than
  // tokens in any text the parser has met (0.44 a token in the benchmark's). Reserving
  // more than is used costs only address space for large arrays (pod_array.h), and
  // build() gives the rest back; should a text need more, the arrays grow.
  kinds_.reserve(tokens + 16);
  nodes_.reserve(tokens + 16);
  children_.reserve(2 * tokens + 16);
  stack_.reserve(1024);
  open_.reserve(256);
}

void TreeBuilder::finish() {
  Open o = open_.back();
  open_.pop_back();
  uint32_t index = static_cast<uint32_t>(nodes_.size());
  uint32_t count = static_cast<uint32_t>(stack_.size()) - o.stack_begin;
  nodes_.reserve(index + 1);
  children_.reserve(children_.size() + count);
  const Element* kids = stack_.data() + o.stack_begin;
  Element* out = children_.data() + children_.size();
  NodeRecord* nodes = nodes_.data();
  for (uint32_t i = 0; i < count; ++i) {
    Element e = kids[i];
    out[i] = e;
    if (e.is_node()) nodes[e.index()].parent = index;
  }
  children_.set_size(children_.size() + count);
  // Its own parent until a parent finishes: the root stays so.
  nodes[index] = {index, static_cast<uint32_t>(children_.size() - count), o.first_token};
  nodes_.set_size(index + 1);
  kinds_.push_back(o.kind);
  stack_.set_size(o.stack_begin);
  stack_.push_back({index | Element::kNodeBit});
}

void TreeBuilder::leaf(NodeKind kind, uint32_t t) {
  uint32_t index = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back({index, static_cast<uint32_t>(children_.size()), t});
  kinds_.push_back(kind);
  children_.push_back({t});
  stack_.push_back({index | Element::kNodeBit});
}

SyntaxTree TreeBuilder::build(std::string text, TokenArrays tokens) {
  uint32_t root = stack_.back().index();
  kinds_.shrink_to_fit();
  nodes_.shrink_to_fit();
  children_.shrink_to_fit();
  return SyntaxTree({std::move(text), std::move(tokens.offsets), std::move(tokens.kinds),
                     std::move(kinds_), std::move(nodes_), std::move(children_), root});
}

}  // namespace spbd::syntax
