// The lossless syntax tree's accessors, printer and dump.
#include "spbd/syntax/tree.h"

#include <cstdio>

namespace spbd::syntax {

std::string_view node_kind_name(NodeKind kind) {
  switch (kind) {
    case NodeKind::File: return "File";
    case NodeKind::Task: return "Task";
    case NodeKind::ParamList: return "ParamList";
    case NodeKind::Param: return "Param";
    case NodeKind::Body: return "Body";
    case NodeKind::MotorStep: return "MotorStep";
    case NodeKind::AchieveStep: return "AchieveStep";
    case NodeKind::CommandStep: return "CommandStep";
    case NodeKind::CallStep: return "CallStep";
    case NodeKind::Block: return "Block";
    case NodeKind::Break: return "Break";
    case NodeKind::Branch: return "Branch";
    case NodeKind::ArgList: return "ArgList";
    case NodeKind::Arg: return "Arg";
    case NodeKind::ValueList: return "ValueList";
    case NodeKind::Value: return "Value";
    case NodeKind::OrGuard: return "OrGuard";
    case NodeKind::AndGuard: return "AndGuard";
    case NodeKind::NotGuard: return "NotGuard";
    case NodeKind::ParenGuard: return "ParenGuard";
    case NodeKind::Atom: return "Atom";
    case NodeKind::Provenance: return "Provenance";
    case NodeKind::Pose: return "Pose";
    case NodeKind::Seen: return "Seen";
    case NodeKind::Error: return "Error";
  }
  return "?";
}

SyntaxTree::SyntaxTree(std::string text, std::vector<Token> tokens, std::vector<NodeData> nodes,
                       std::vector<Element> children, uint32_t root)
    : text_(std::move(text)),
      tokens_(std::move(tokens)),
      nodes_(std::move(nodes)),
      children_(std::move(children)),
      root_(root) {
  // The lexer reserves for a token every few bytes and the builder grows its arrays by
  // doubling; a tree is kept for long, so it gives back what it does not use.
  tokens_.shrink_to_fit();
  nodes_.shrink_to_fit();
  children_.shrink_to_fit();
}

uint32_t SyntaxTree::token_end(uint32_t t) const {
  return t + 1 < tokens_.size() ? tokens_[t + 1].offset : tokens_[t].offset;
}

std::string_view SyntaxTree::token_text(uint32_t t) const {
  return std::string_view(text_).substr(tokens_[t].offset, token_end(t) - tokens_[t].offset);
}

std::span<const Element> SyntaxTree::children_of(uint32_t n) const {
  const NodeData& d = nodes_[n];
  return {children_.data() + d.children_begin, d.children_count};
}

size_t SyntaxTree::memory_bytes() const {
  return text_.capacity() + tokens_.capacity() * sizeof(Token) +
         nodes_.capacity() * sizeof(NodeData) + children_.capacity() * sizeof(Element) +
         sizeof(*this);
}

// An empty Node (a view's missing part) answers as an Error node without children, so
// that accessors of empty views return empty results instead of dereferencing null.
NodeKind Node::kind() const { return tree_ ? tree_->node_data(index_).kind : NodeKind::Error; }
std::span<const Element> Node::children() const {
  return tree_ ? tree_->children_of(index_) : std::span<const Element>();
}

Node Node::parent() const {
  if (!tree_) return Node();
  uint32_t p = tree_->node_data(index_).parent;
  return p == index_ ? Node() : Node(tree_, p);
}

Node Node::child(NodeKind kind) const {
  for (Element e : children())
    if (e.is_node() && tree_->node_data(e.index()).kind == kind) return Node(tree_, e.index());
  return Node();
}

std::vector<Node> Node::child_nodes() const {
  std::vector<Node> out;
  for (Element e : children())
    if (e.is_node()) out.emplace_back(tree_, e.index());
  return out;
}

uint32_t Node::child_token(TokenKind kind) const {
  for (Element e : children())
    if (!e.is_node() && tree_->token_kind(e.index()) == kind) return e.index();
  return UINT32_MAX;
}

uint32_t Node::begin() const {
  return tree_ ? tree_->token_offset(tree_->node_data(index_).first_token) : 0;
}

uint32_t Node::end() const {
  if (!tree_) return 0;
  const NodeData& d = tree_->node_data(index_);
  return d.end_token == d.first_token ? begin() : tree_->token_end(d.end_token - 1);
}

std::string_view Node::text() const {
  return tree_ ? tree_->text().substr(begin(), end() - begin()) : std::string_view();
}

uint32_t Node::first_significant_token() const {
  if (!tree_) return UINT32_MAX;
  const NodeData& d = tree_->node_data(index_);
  for (uint32_t t = d.first_token; t < d.end_token; ++t)
    if (!is_trivia(tree_->token_kind(t))) return t;
  return UINT32_MAX;
}

namespace {

// Visits elements depth first without recursion (the tree may be deep in bad input).
template <class OnToken, class OnNode>
void walk(const SyntaxTree& tree, OnToken on_token, OnNode on_node) {
  struct Frame {
    uint32_t node;
    uint32_t next;
  };
  std::vector<Frame> stack{{tree.root().index(), 0}};
  on_node(tree.root().index(), 0);
  while (!stack.empty()) {
    Frame& f = stack.back();
    auto kids = tree.children_of(f.node);
    if (f.next == kids.size()) {
      stack.pop_back();
      continue;
    }
    Element e = kids[f.next++];
    if (e.is_node()) {
      on_node(e.index(), stack.size());
      stack.push_back({e.index(), 0});
    } else {
      on_token(e.index(), stack.size());
    }
  }
}

}  // namespace

std::string print(const SyntaxTree& tree) {
  std::string out;
  out.reserve(tree.text().size());
  walk(tree, [&](uint32_t t, size_t) { out += tree.token_text(t); }, [](uint32_t, size_t) {});
  return out;
}

std::string dump(const SyntaxTree& tree) {
  std::string out;
  walk(
      tree,
      [&](uint32_t t, size_t depth) {
        out.append(depth * 2, ' ');
        out += describe(tree.token_kind(t));
        out += ' ';
        for (char c : tree.token_text(t)) {
          if (c == '\n') out += "\\n";
          else if (c == '\r') out += "\\r";
          else if (static_cast<unsigned char>(c) < 0x20) out += "\\x" + std::to_string(c);
          else out += c;
        }
        out += '\n';
      },
      [&](uint32_t n, size_t depth) {
        out.append(depth * 2, ' ');
        out += node_kind_name(tree.node_data(n).kind);
        out += '\n';
      });
  return out;
}

}  // namespace spbd::syntax
