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

SyntaxTree::SyntaxTree(Parts p)
    : text_(std::move(p.text)),
      token_offsets_(std::move(p.token_offsets)),
      token_kinds_(std::move(p.token_kinds)),
      node_kinds_(std::move(p.node_kinds)),
      nodes_(std::move(p.nodes)),
      children_(std::move(p.children)),
      root_(p.root) {}

std::string_view SyntaxTree::token_text(uint32_t t) const {
  return std::string_view(text_).substr(token_offsets_[t], token_end(t) - token_offsets_[t]);
}

NodeData SyntaxTree::node_data(uint32_t n) const {
  const NodeRecord& r = nodes_[n];
  return {node_kinds_[n], r.parent, r.children_begin, static_cast<uint32_t>(children_of(n).size()),
          r.first_token, end_token(n)};
}

// A node's last child is its last token, or a node that ends where it ends: a walk down
// last children, as long as the node is deep.
uint32_t SyntaxTree::end_token(uint32_t n) const {
  for (;;) {
    std::span<const Element> kids = children_of(n);
    if (kids.empty()) return nodes_[n].first_token;
    if (!kids.back().is_node()) return kids.back().index() + 1;
    n = kids.back().index();
  }
}

size_t SyntaxTree::memory_bytes() const {
  return text_.capacity() + token_offsets_.capacity() * sizeof(uint32_t) +
         token_kinds_.capacity() * sizeof(TokenKind) + node_kinds_.capacity() * sizeof(NodeKind) +
         nodes_.capacity() * sizeof(NodeRecord) + children_.capacity() * sizeof(Element) +
         sizeof(*this);
}


Node Node::parent() const {
  if (!tree_) return Node();
  uint32_t p = tree_->node_record(index_).parent;
  return p == index_ ? Node() : Node(tree_, p);
}

Node Node::child(NodeKind kind) const {
  for (Element e : children())
    if (e.is_node() && tree_->node_kind(e.index()) == kind) return Node(tree_, e.index());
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
  return tree_ ? tree_->token_offset(tree_->node_record(index_).first_token) : 0;
}

uint32_t Node::end() const {
  if (!tree_) return 0;
  const NodeRecord& d = tree_->node_record(index_);
  uint32_t end = tree_->end_token(index_);
  return end == d.first_token ? begin() : tree_->token_end(end - 1);
}

std::string_view Node::text() const {
  return tree_ ? tree_->text().substr(begin(), end() - begin()) : std::string_view();
}

uint32_t Node::first_significant_token() const {
  if (!tree_) return UINT32_MAX;
  const NodeRecord& d = tree_->node_record(index_);
  for (uint32_t t = d.first_token, end = tree_->end_token(index_); t < end; ++t)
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
        out += node_kind_name(tree.node_kind(n));
        out += '\n';
      });
  return out;
}

}  // namespace spbd::syntax
