// Builds the flat tree from start/token/finish events, as the parser walks the tokens.
#pragma once

#include <cstdint>
#include <vector>

#include "spbd/syntax/tree.h"

namespace spbd::syntax {

class TreeBuilder {
 public:
  struct Checkpoint {
    uint32_t stack_size;
    uint32_t token;
  };

  Checkpoint checkpoint(uint32_t token) const {
    return {static_cast<uint32_t>(stack_.size()), token};
  }
  void token(uint32_t t) { stack_.push_back({t}); }
  void start(NodeKind kind, uint32_t first_token) {
    open_.push_back({kind, static_cast<uint32_t>(stack_.size()), first_token});
  }
  // Opens a node that adopts everything added since the checkpoint (e.g. the left
  // operand of an 'and' seen only after the operand was parsed).
  void start_at(Checkpoint cp, NodeKind kind) { open_.push_back({kind, cp.stack_size, cp.token}); }
  void finish(uint32_t end_token);
  size_t open_count() const { return open_.size(); }
  // The finished tree; call when only the root was finished.
  SyntaxTree build(std::string text, std::vector<Token> tokens);

 private:
  struct Open {
    NodeKind kind;
    uint32_t stack_begin;
    uint32_t first_token;
  };
  std::vector<NodeData> nodes_;
  std::vector<Element> children_;
  std::vector<Element> stack_;
  std::vector<Open> open_;
};

}  // namespace spbd::syntax
