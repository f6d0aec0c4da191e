// The lossless syntax tree: immutable, flat arrays, every byte of the input in a token.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/lexer.h"
#include "spbd/syntax/pod_array.h"

namespace spbd::syntax {

enum class NodeKind : uint8_t {
  File,
  Task,         // task NAME [ParamList] [from STRING] Body
  ParamList,    // ( Param, ... )
  Param,        // NAME [= value]
  Body,         // { items }
  MotorStep,    // forward [until Guard] [Provenance]
  AchieveStep,  // achieve Atom [Provenance]
  CommandStep,  // goto ( values ) [Provenance]
  CallStep,     // NAME [ArgList]
  Block,        // and|or|loop [count] Body
  Break,        // break when Guard
  Branch,       // on Guard -> step
  ArgList,      // ( Arg, ... )
  Arg,          // NAME = value
  ValueList,    // ( value, ... ) of an atom or a command
  Value,        // NUMBER | NAME | _
  OrGuard,      // Guard or Guard
  AndGuard,     // Guard and Guard
  NotGuard,     // not Guard
  ParenGuard,   // ( Guard )
  Atom,         // NAME [ValueList]
  Provenance,   // [Pose] [guessed] [Seen]
  Pose,         // @ ( x , y , a )
  Seen,         // seen { atoms }
  Error,        // text the parser could not make sense of
};

std::string_view node_kind_name(NodeKind kind);

// A child is a node or a token; the high bit tells which.
struct Element {
  uint32_t bits;
  static constexpr uint32_t kNodeBit = 0x80000000u;
  bool is_node() const { return bits & kNodeBit; }
  uint32_t index() const { return bits & ~kNodeBit; }
};

// What the tree records of a node, assembled by SyntaxTree::node_data().
struct NodeData {
  NodeKind kind;
  uint32_t parent;          // index of the parent node; the root is its own parent
  uint32_t children_begin;  // into the tree's array of children
  uint32_t children_count;
  uint32_t first_token;  // the node covers tokens [first_token, end_token)
  uint32_t end_token;
};

// A node as the tree stores it, in 12 bytes; its kind is in an array of its own. What can
// be found is not stored: its children end where the next node's begin (nodes are numbered
// as they finish, and each appends its children to the array when it finishes), and its
// tokens end where its last child's do (SyntaxTree::end_token).
struct NodeRecord {
  uint32_t parent;
  uint32_t children_begin;
  uint32_t first_token;
};

class SyntaxTree;

// A handle on a node: cheap to copy, valid while its tree lives.
class Node {
 public:
  Node() = default;
  Node(const SyntaxTree* tree, uint32_t index) : tree_(tree), index_(index) {}
  explicit operator bool() const { return tree_ != nullptr; }
  bool operator==(const Node& o) const { return tree_ == o.tree_ && index_ == o.index_; }

  NodeKind kind() const;
  uint32_t index() const { return index_; }
  const SyntaxTree& tree() const { return *tree_; }
  std::span<const Element> children() const;
  Node parent() const;             // empty for the root
  Node child(NodeKind kind) const;  // the first child node of that kind, or empty
  std::vector<Node> child_nodes() const;
  // The first child token of that kind, as a token index, or UINT32_MAX.
  uint32_t child_token(TokenKind kind) const;
  uint32_t begin() const;  // byte range of the node, trivia inside it included
  uint32_t end() const;
  std::string_view text() const;
  // The first significant token of the node (UINT32_MAX if none).
  uint32_t first_significant_token() const;

 private:
  const SyntaxTree* tree_ = nullptr;
  uint32_t index_ = 0;
};

class SyntaxTree {
 public:
  // The parts, as TreeBuilder makes them: token i spans [token_offsets[i], token_offsets[i + 1])
  // and the last token is Eof; node_kinds and nodes are parallel.
  struct Parts {
    std::string text;
    PodArray<uint32_t> token_offsets;
    PodArray<TokenKind> token_kinds;
    PodArray<NodeKind> node_kinds;
    PodArray<NodeRecord> nodes;
    PodArray<Element> children;
    uint32_t root = 0;
  };
  explicit SyntaxTree(Parts parts);

  Node root() const { return Node(this, root_); }
  std::string_view text() const { return text_; }
  size_t token_count() const { return token_kinds_.size(); }
  TokenKind token_kind(uint32_t t) const { return token_kinds_[t]; }
  uint32_t token_offset(uint32_t t) const { return token_offsets_[t]; }
  uint32_t token_end(uint32_t t) const {
    return t + 1 < token_offsets_.size() ? token_offsets_[t + 1] : token_offsets_[t];
  }
  std::string_view token_text(uint32_t t) const;
  NodeKind node_kind(uint32_t n) const { return node_kinds_[n]; }
  const NodeRecord& node_record(uint32_t n) const { return nodes_[n]; }
  NodeData node_data(uint32_t n) const;
  // The token after node n's last one (its first token if it has none).
  uint32_t end_token(uint32_t n) const;
  std::span<const Element> children_of(uint32_t n) const {
    uint32_t begin = nodes_[n].children_begin;
    size_t end = n + 1 < nodes_.size() ? nodes_[n + 1].children_begin : children_.size();
    return {children_.data() + begin, end - begin};
  }
  size_t node_count() const { return nodes_.size(); }
  // Bytes held by the tree's arrays (their capacity), the text included.
  size_t memory_bytes() const;

 private:
  std::string text_;
  PodArray<uint32_t> token_offsets_;
  PodArray<TokenKind> token_kinds_;
  PodArray<NodeKind> node_kinds_;
  PodArray<NodeRecord> nodes_;
  PodArray<Element> children_;
  uint32_t root_;
};

// Inline: the formatter and the views ask these of every node.
// An empty Node (a view's missing part) answers as an Error node without children, so
// that accessors of empty views return empty results instead of dereferencing null.
inline NodeKind Node::kind() const { return tree_ ? tree_->node_kind(index_) : NodeKind::Error; }
inline std::span<const Element> Node::children() const {
  return tree_ ? tree_->children_of(index_) : std::span<const Element>();
}

// The text of the tree, rebuilt by walking every token of every node in order.
// For a tree from parse(text), print(tree) == text: the parser loses nothing.
std::string print(const SyntaxTree& tree);

// An indented dump of the tree for tests: one line per node and token.
std::string dump(const SyntaxTree& tree);

}  // namespace spbd::syntax
