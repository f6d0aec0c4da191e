// Builds the flat tree from start/token/finish events, as the parser walks the tokens.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spbd/syntax/tree.h"
#include "syntax/tokens.h"

namespace spbd::syntax {

class TreeBuilder {
 public:
  struct Checkpoint {
    uint32_t stack_size;
    uint32_t token;
  };

  // Room for the nodes of `tokens` tokens, so that the arrays do not grow while parsing.
  explicit TreeBuilder(size_t tokens);

  Checkpoint checkpoint(uint32_t token) const {
    return {static_cast<uint32_t>(stack_.size()), token};
  }
  void token(uint32_t t) { stack_.push_back({t}); }
  // Tokens [begin, end), in order. (Writing four with one store, whatever their number,
  // was 3 % slower in all than this loop.)
  void tokens(uint32_t begin, uint32_t end) {
    for (uint32_t t = begin; t < end; ++t) stack_.push_back({t});
  }
  void start(NodeKind kind, uint32_t first_token) {
    open_.push_back({kind, static_cast<uint32_t>(stack_.size()), first_token});
  }
  // Opens a node that adopts everything added since the checkpoint (e.g. the left
  // operand of an 'and' seen only after the operand was parsed).
  void start_at(Checkpoint cp, NodeKind kind) { open_.push_back({kind, cp.stack_size, cp.token}); }
  // Closes the last node opened: its children are what was added since it was opened.
  void finish();
  // A node of one token, as start(kind, t); token(t); finish() makes it, faster: a
  // third of all nodes are values.
  void leaf(NodeKind kind, uint32_t t);
  size_t open_count() const { return open_.size(); }
  // The finished tree; call when only the root was finished.
  SyntaxTree build(std::string text, TokenArrays tokens);

 private:
  struct Open {
    NodeKind kind;
    uint32_t stack_begin;
    uint32_t first_token;
  };
  PodArray<NodeKind> kinds_;
  PodArray<NodeRecord> nodes_;
  PodArray<Element> children_;
  PodArray<Element> stack_;  // children of the open nodes, in order
  std::vector<Open> open_;
};

}  // namespace spbd::syntax
