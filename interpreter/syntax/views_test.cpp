// Unit tests of the typed views: names, values, parameters, recordings, guards and
// provenance read back from the tree, and empty views for missing parts.
#include "spbd/syntax/views.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "spbd/syntax/parser.h"

namespace spbd::syntax {
namespace {

// A parsed file kept alive with the views taken from it.
struct Parsed {
  ParseResult result;
  explicit Parsed(std::string_view text) : result(parse(std::string(text))) {
    EXPECT_EQ(print(*result.tree), text);
    EXPECT_TRUE(result.diagnostics.empty())
        << render_all(result.diagnostics, SourceText("input.task", text));
  }
  FileView file() const { return FileView(*result.tree); }
  TaskView task(size_t i = 0) const { return file().tasks().at(i); }
  // The i-th item of the first task's body.
  Node item(size_t i) const { return task().body().items().at(i); }
  std::string_view text(Span s) const { return result.tree->text().substr(s.begin, s.end - s.begin); }
};

TEST(Views, TasksInOrderWithTheirNames) {
  Parsed p("# c\ntask a {}\ntask b_2 {}\n");
  auto tasks = p.file().tasks();
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].name(), "a");
  EXPECT_EQ(tasks[1].name(), "b_2");
  EXPECT_EQ(p.text(tasks[1].name_span()), "b_2");
}

TEST(Views, ParametersAndTheirDefaults) {
  Parsed p("task square(side = 1.0, turns = -4, who, any = _, speed = fast) {}");
  auto params = p.task().params();
  ASSERT_EQ(params.size(), 5u);
  EXPECT_EQ(params[0].name(), "side");
  EXPECT_EQ(params[0].default_value().kind(), ValueView::Kind::Number);
  EXPECT_DOUBLE_EQ(params[0].default_value().number(), 1.0);
  EXPECT_DOUBLE_EQ(params[1].default_value().number(), -4.0);
  EXPECT_EQ(params[2].name(), "who");
  EXPECT_FALSE(params[2].default_value());
  EXPECT_EQ(params[3].default_value().kind(), ValueView::Kind::Any);
  EXPECT_EQ(params[4].default_value().kind(), ValueView::Kind::Name);
  EXPECT_EQ(params[4].default_value().text(), "fast");
  EXPECT_EQ(p.text(params[4].name_span()), "speed");
}

TEST(Views, NumbersAsWritten) {
  Parsed p("task t(a = +2.5, b = .5, c = 1e3, d = -0.25E-2, e = 7.) {}");
  auto params = p.task().params();
  ASSERT_EQ(params.size(), 5u);
  EXPECT_DOUBLE_EQ(params[0].default_value().number(), 2.5);
  EXPECT_EQ(params[0].default_value().text(), "+2.5");
  EXPECT_DOUBLE_EQ(params[1].default_value().number(), 0.5);
  EXPECT_DOUBLE_EQ(params[2].default_value().number(), 1000.0);
  EXPECT_DOUBLE_EQ(params[3].default_value().number(), -0.0025);
  EXPECT_DOUBLE_EQ(params[4].default_value().number(), 7.0);
}

TEST(Views, RecordingIsUnquoted) {
  EXPECT_EQ(Parsed("task t from \"demos/demo_3.json\" {}").task().recording(), "demos/demo_3.json");
  EXPECT_EQ(Parsed("task t from \"a \\\"b\\\" \\\\c\" {}").task().recording(), "a \"b\" \\c");
  EXPECT_EQ(Parsed("task t {}").task().recording(), std::nullopt);
}

TEST(Views, MotorStepWordGuardAndProvenance) {
  Parsed p("task t {\n  forward until movedBy(1.02) @(1.02, 0.00, -90) seen { at(1, 2) clear(front) }\n}");
  StepView s(p.item(0));
  EXPECT_EQ(s.kind(), NodeKind::MotorStep);
  EXPECT_EQ(s.word(), "forward");
  EXPECT_EQ(p.text(s.word_span()), "forward");
  GuardView g = s.guard();
  ASSERT_EQ(g.kind(), GuardView::Kind::Atom);
  EXPECT_EQ(g.atom().name(), "movedBy");
  ASSERT_EQ(g.atom().args().size(), 1u);
  EXPECT_DOUBLE_EQ(g.atom().args()[0].number(), 1.02);
  ProvenanceView pv = s.provenance();
  ASSERT_TRUE(pv.has_pose());
  auto pose = pv.pose();
  ASSERT_EQ(pose.size(), 3u);
  EXPECT_EQ(pose[1].text(), "0.00");
  EXPECT_DOUBLE_EQ(pose[2].number(), -90.0);
  EXPECT_EQ(p.text(pv.pose_span()), "@(1.02, 0.00, -90)");
  auto seen = pv.seen();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].name(), "at");
  EXPECT_EQ(seen[1].args()[0].text(), "front");
}

TEST(Views, GuessedProvenance) {
  Parsed p("task t {\n  forward until movedBy(1.02) @(1.02, 0.00, 0) guessed seen { clear(front) }\n"
           "  forward until movedBy(1) guessed\n  forward until movedBy(1) @(1, 0, 0)\n}");
  ProvenanceView first = StepView(p.item(0)).provenance();
  EXPECT_TRUE(first.guessed());
  EXPECT_EQ(p.text(first.guessed_span()), "guessed");
  EXPECT_EQ(first.seen().size(), 1u);
  ProvenanceView alone = StepView(p.item(1)).provenance();
  ASSERT_TRUE(alone);
  EXPECT_TRUE(alone.guessed());
  EXPECT_FALSE(alone.has_pose());
  EXPECT_FALSE(StepView(p.item(2)).provenance().guessed());
  EXPECT_FALSE(ProvenanceView().guessed());
}

TEST(Views, MotorStepWithoutGuardOrProvenance) {
  Parsed p("task t { turn_left }");
  StepView s(p.item(0));
  EXPECT_FALSE(s.guard());
  EXPECT_EQ(s.guard().kind(), GuardView::Kind::Broken);
  EXPECT_FALSE(s.provenance());
  EXPECT_FALSE(s.provenance().has_pose());
  EXPECT_TRUE(s.provenance().pose().empty());
  EXPECT_TRUE(s.provenance().seen().empty());
}

TEST(Views, AchieveGoal) {
  Parsed p("task t { achieve at(0, -1) seen { clear(front) } }");
  StepView s(p.item(0));
  EXPECT_EQ(s.kind(), NodeKind::AchieveStep);
  EXPECT_EQ(s.goal().name(), "at");
  EXPECT_TRUE(s.goal().has_parens());
  ASSERT_EQ(s.goal().args().size(), 2u);
  EXPECT_DOUBLE_EQ(s.goal().args()[1].number(), -1.0);
  EXPECT_FALSE(s.provenance().has_pose());
  EXPECT_EQ(s.provenance().seen().size(), 1u);
}

TEST(Views, CommandValues) {
  Parsed p("task t { goto(1.5, y) @(1, 2, 3); turn_by(-45) }");
  StepView go(p.item(0));
  EXPECT_EQ(go.kind(), NodeKind::CommandStep);
  EXPECT_EQ(go.word(), "goto");
  EXPECT_TRUE(go.has_arg_parens());
  auto v = go.values();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].kind(), ValueView::Kind::Number);
  EXPECT_EQ(v[1].kind(), ValueView::Kind::Name);
  EXPECT_TRUE(go.provenance().has_pose());
  EXPECT_DOUBLE_EQ(StepView(p.item(1)).values().at(0).number(), -45.0);
}

TEST(Views, CallArguments) {
  Parsed p("task t { square(side = 2.5, who = _); patrol; patrol() }");
  CallView c(p.item(0));
  EXPECT_EQ(c.kind(), NodeKind::CallStep);
  EXPECT_EQ(c.word(), "square");
  auto args = c.args();
  ASSERT_EQ(args.size(), 2u);
  EXPECT_EQ(args[0].name(), "side");
  EXPECT_DOUBLE_EQ(args[0].value().number(), 2.5);
  EXPECT_EQ(p.text(args[1].name_span()), "who");
  EXPECT_EQ(args[1].value().kind(), ValueView::Kind::Any);
  EXPECT_FALSE(CallView(p.item(1)).has_arg_parens());
  EXPECT_TRUE(CallView(p.item(1)).args().empty());
  EXPECT_TRUE(CallView(p.item(2)).has_arg_parens());
  EXPECT_TRUE(CallView(p.item(2)).args().empty());
}

TEST(Views, Blocks) {
  Parsed p("task t(n = 2) {\n  loop 3 { forward; backward }\n  or { a }\n  and {}\n  loop n {}\n  loop {}\n}");
  BlockView loop3(p.item(0));
  EXPECT_EQ(loop3.block_kind(), BlockView::Kind::Loop);
  EXPECT_EQ(p.text(loop3.keyword_span()), "loop");
  EXPECT_DOUBLE_EQ(loop3.count().number(), 3.0);
  EXPECT_EQ(loop3.body().items().size(), 2u);
  EXPECT_EQ(BlockView(p.item(1)).block_kind(), BlockView::Kind::Or);
  EXPECT_EQ(BlockView(p.item(2)).block_kind(), BlockView::Kind::And);
  EXPECT_TRUE(BlockView(p.item(2)).body().items().empty());
  EXPECT_EQ(BlockView(p.item(3)).count().kind(), ValueView::Kind::Name);
  EXPECT_EQ(BlockView(p.item(3)).count().text(), "n");
  EXPECT_FALSE(BlockView(p.item(4)).count());
}

TEST(Views, BreakAndBranch) {
  Parsed p("task t {\n  break when adjacent(front) and not clear(_)\n  on hit(x) -> loop { back_off }\n}");
  BreakView b(p.item(0));
  ASSERT_EQ(b.guard().kind(), GuardView::Kind::And);
  auto ops = b.guard().operands();
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0].atom().name(), "adjacent");
  ASSERT_EQ(ops[1].kind(), GuardView::Kind::Not);
  EXPECT_EQ(ops[1].operands().at(0).atom().args().at(0).kind(), ValueView::Kind::Any);
  BranchView br(p.item(1));
  EXPECT_EQ(br.guard().atom().name(), "hit");
  StepView h = br.handler();
  ASSERT_EQ(h.kind(), NodeKind::Block);
  EXPECT_EQ(BlockView(h.node()).body().items().size(), 1u);
}

TEST(Views, GuardKindsAndParentheses) {
  Parsed p("task t { forward until (a or b) and c }");
  GuardView g = StepView(p.item(0)).guard();
  ASSERT_EQ(g.kind(), GuardView::Kind::And);
  GuardView paren = g.operands().at(0);
  ASSERT_EQ(paren.kind(), GuardView::Kind::Paren);
  ASSERT_EQ(paren.operands().size(), 1u);
  EXPECT_EQ(paren.operands()[0].kind(), GuardView::Kind::Or);
  EXPECT_EQ(p.text(paren.span()), "(a or b)");
  EXPECT_EQ(p.text(g.span()), "(a or b) and c");
}

TEST(Views, AtomWithoutParens) {
  Parsed p("task t { forward until bumped }");
  AtomView a = StepView(p.item(0)).guard().atom();
  EXPECT_EQ(a.name(), "bumped");
  EXPECT_FALSE(a.has_parens());
  EXPECT_TRUE(a.args().empty());
}

TEST(Views, SpansLeaveOutTrivia) {
  Parsed p("task t {\n  # why\n  forward   until movedBy(1)   # trailing\n}");
  Node step = p.item(0);
  EXPECT_EQ(p.text(StepView(step).span()), "forward   until movedBy(1)");
  EXPECT_EQ(p.text(p.task().body().span()), p.result.tree->text().substr(7));
  EXPECT_EQ(p.task().body().open_offset(), 7u);
}

TEST(Views, BodyItemsAreStepsBreaksAndBranches) {
  Parsed p("task t { forward; break when a; on b -> c; loop {} }");
  auto items = p.task().body().items();
  ASSERT_EQ(items.size(), 4u);
  EXPECT_EQ(items[0].kind(), NodeKind::MotorStep);
  EXPECT_EQ(items[1].kind(), NodeKind::Break);
  EXPECT_EQ(items[2].kind(), NodeKind::Branch);
  EXPECT_EQ(items[3].kind(), NodeKind::Block);
}

// "A missing part gives an empty view": every accessor of an empty view answers empty.
TEST(Views, EmptyViewsAnswerEmpty) {
  StepView none;
  EXPECT_FALSE(none);
  EXPECT_EQ(none.kind(), NodeKind::Error);
  EXPECT_EQ(none.word(), "");
  EXPECT_FALSE(none.guard());
  EXPECT_FALSE(none.goal());
  EXPECT_FALSE(none.goal().has_parens());
  EXPECT_TRUE(none.values().empty());
  EXPECT_FALSE(none.has_arg_parens());
  EXPECT_FALSE(none.provenance().has_pose());
  EXPECT_TRUE(CallView().args().empty());
  EXPECT_EQ(BlockView().block_kind(), BlockView::Kind::And);
  EXPECT_FALSE(BlockView().body());
  EXPECT_EQ(ValueView().kind(), ValueView::Kind::Name);
  EXPECT_EQ(ValueView().text(), "");
  EXPECT_EQ(ValueView().number(), 0.0);
  EXPECT_EQ(GuardView().kind(), GuardView::Kind::Broken);
  EXPECT_TRUE(GuardView().operands().empty());
  EXPECT_FALSE(BranchView().handler());
  EXPECT_TRUE(TaskView().params().empty());
  EXPECT_EQ(TaskView().recording(), std::nullopt);
  EXPECT_TRUE(BodyView().items().empty());
  EXPECT_FALSE(Node().parent());
  EXPECT_EQ(Node().text(), "");
}

TEST(Views, MissingPartsOfBrokenTextAreEmpty) {
  // A branch without its step, a block without its body, an achieve without its goal:
  // the views say so, they do not crash.
  auto first_item = [](const ParseResult& r) {
    EXPECT_FALSE(r.ok());
    return FileView(*r.tree).tasks().at(0).body().items().at(0);
  };
  auto branch = parse("task t { on a -> }");
  StepView h = BranchView(first_item(branch)).handler();
  EXPECT_FALSE(h);
  EXPECT_FALSE(h.goal().has_parens());
  EXPECT_TRUE(h.provenance().seen().empty());
  auto loop = parse("task t { loop }");
  EXPECT_FALSE(BlockView(first_item(loop)).body());
  EXPECT_TRUE(BlockView(first_item(loop)).body().items().empty());
  auto achieve = parse("task t { achieve }");
  EXPECT_FALSE(StepView(first_item(achieve)).goal());
  EXPECT_TRUE(StepView(first_item(achieve)).goal().args().empty());
}

TEST(Views, UnquoteKeepsEscapedCharacters) {
  EXPECT_EQ(unquote("\"a\\\\b\""), "a\\b");
  EXPECT_EQ(unquote("\"unterminated"), "unterminated");
  EXPECT_EQ(unquote("\"\""), "");
}

}  // namespace
}  // namespace spbd::syntax
