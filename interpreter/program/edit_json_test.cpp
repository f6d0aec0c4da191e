// The JSON form of the edits, and every edit applied through it to the commented fixture:
// each result must check cleanly (not only parse), and undo must restore the bytes.
#include "spbd/program/edit_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "spbd/program/program.h"

namespace spbd::program {
namespace {

std::string fixture() {
  std::ifstream in(SPBD_SOURCE_DIR "/tests/edits/commented.task", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

syntax::Edit from_json(const std::string& j) {
  EditFromJson r = edit_from_json(j);
  EXPECT_TRUE(r.edit) << j << ": " << r.error;
  return r.edit.value_or(syntax::Edit{});
}

std::string error_of(const std::string& j) {
  EditFromJson r = edit_from_json(j);
  EXPECT_FALSE(r.edit) << j;
  return r.error;
}

TEST(EditJson, ReadsTheEditorsForm) {
  syntax::Edit e = from_json(R"j({"op": "choose", "task": "demo_1", "step": "3", "atom": "at(1.02, 0.00)"})j");
  EXPECT_EQ(e.op, syntax::EditOp::Choose);
  EXPECT_EQ(e.task, "demo_1");
  EXPECT_EQ(e.step, "3");
  EXPECT_EQ(e.atom, "at(1.02, 0.00)");
  EXPECT_EQ(from_json(R"j({"op": "discard", "task": "t", "step": 4})j").step, "4");
  EXPECT_TRUE(from_json(R"j({"op": "break_not", "task": "t", "guard": "clear(front)"})j").negate);
  EXPECT_TRUE(from_json(R"j({"op": "break", "task": "t", "guard": "a", "negate": true})j").negate);
  syntax::Edit c = from_json(R"j({"op": "combine", "how": "loop", "name": "p", "tasks": ["a", "b"]})j");
  EXPECT_EQ(c.tasks, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(from_json(R"j({"op": "param", "task": "t", "step": "1", "atom": "goto", "name": "x", "arg": 2})j").arg, 2);
  syntax::Edit m = from_json(R"j({"op": "motor", "task": "t", "step": "2", "motor": "forward"})j");
  EXPECT_EQ(m.op, syntax::EditOp::Motor);
  EXPECT_EQ(m.name, "forward");
  EXPECT_EQ(error_of(R"j({"op": "motor", "task": "t", "step": "2", "name": "forward"})j"), "this edit needs \"motor\"");
}

TEST(EditJson, RoundTrips) {
  for (const char* j : {R"j({"atom":"at(1.02, 0.00)","op":"choose","step":"3","task":"demo_1"})j",
                        R"j({"guard":"a","negate":true,"op":"break","step":"2","task":"t"})j",
                        R"j({"guard":"adjacent(front)","handler":"back_off","op":"branch","task":"t"})j",
                        R"j({"how":"or","name":"either","op":"combine","tasks":["a","b"]})j",
                        R"j({"new":"x\ny","offset":12,"old":"\"q\"","op":"replace"})j",
                        R"j({"name":"leg","op":"rename","task":"patrol_step"})j",
                        R"j({"motor":"forward","op":"motor","step":"5","task":"demo_1"})j"})
    EXPECT_EQ(edit_to_json(from_json(j)), j);
}

TEST(EditJson, MistakesAreClear) {
  EXPECT_EQ(error_of(R"j({"op": "choose", "task": "demo_1")j"),
            "this edit is not valid JSON (parse error at line 1, column 34: syntax error while parsing object - "
            "unexpected end of input; expected '}')");
  EXPECT_EQ(error_of(R"j(["choose"])j"),
            "an edit is a JSON object, as in {\"op\": \"accept\", \"task\": \"demo_1\", \"step\": \"3\"}");
  EXPECT_EQ(error_of(R"j({"op": "chose", "task": "t"})j").substr(0, 47), "unknown op 'chose'; the ops are choose, unchoos");
  EXPECT_EQ(error_of(R"j({"task": "t"})j"), "this edit needs \"op\"");
  EXPECT_EQ(error_of(R"j({"op": "choose", "task": "t", "step": "1"})j"), "this edit needs \"atom\"");
  EXPECT_EQ(error_of(R"j({"op": "accept", "task": 3, "step": "1"})j"), "\"task\" must be a string");
  EXPECT_EQ(error_of(R"j({"op": "accept", "task": "t", "step": "1", "atom": "x"})j"), "'accept' takes no key 'atom'");
  EXPECT_EQ(error_of(R"j({"op": "combine", "how": "and", "name": "x", "tasks": "a"})j"),
            "\"tasks\" must be a list of task names, as in [\"a\", \"b\"]");
  EXPECT_EQ(error_of(R"j({"op": "replace", "offset": -1, "old": "", "new": ""})j"), "\"offset\" must be a whole number");
}

// Every operation, as the editor would send it, on the fixture full of comments.
const char* kEverything[] = {
    R"j({"op": "choose", "task": "demo_1", "step": "1", "atom": "at(1.02, 0.00)"})j",
    R"j({"op": "unchoose", "task": "demo_1", "step": "1", "atom": "movedBy"})j",
    R"j({"op": "accept", "task": "demo_1", "step": "2"})j",
    R"j({"op": "set_args", "task": "demo_1", "step": "1", "atom": "movedBy", "args": "1.0"})j",
    R"j({"op": "add", "task": "demo_1", "step": "3", "atom": "clear(front)"})j",
    R"j({"op": "discard", "task": "demo_1", "step": "4.2"})j",
    R"j({"op": "insert", "task": "demo_1", "step": "3", "text": "turn_right until turnedBy(10) @(1, 1, 80)"})j",
    R"j({"op": "break", "task": "demo_1", "guard": "adjacent(front)"})j",
    R"j({"op": "break_not", "task": "demo_1", "step": "4", "guard": "clear(front) and clear(left)"})j",
    R"j({"op": "unbreak", "task": "patrol"})j",
    R"j({"op": "branch", "task": "patrol", "guard": "adjacent(front)", "handler": "patrol_step"})j",
    R"j({"op": "combine", "how": "loop", "name": "forever", "tasks": ["patrol", "patrol_step"]})j",
    R"j({"op": "combine", "how": "or", "name": "either", "tasks": ["demo_1", "patrol"]})j",
    R"j({"op": "param", "task": "demo_1", "step": "1", "atom": "movedBy", "name": "distance"})j",
    R"j({"op": "param", "task": "patrol", "step": "2", "atom": "goto", "name": "far", "arg": 1})j",
    R"j({"op": "rename", "task": "patrol_step", "name": "leg"})j",
    R"j({"op": "motor", "task": "demo_1", "step": "5", "motor": "forward"})j",
};

TEST(EditJson, EveryEditOfTheFixtureChecksCleanlyAndUndoes) {
  std::string text = fixture();
  ASSERT_TRUE(check_text(text).ok());
  for (const char* j : kEverything) {
    syntax::EditOutcome o = syntax::apply_edit(text, from_json(j));
    ASSERT_TRUE(o.ok()) << j << ": " << o.error.message;
    CheckResult c = check_text(o.result->text);
    EXPECT_TRUE(c.ok()) << j << ":\n" << (c.diagnostics.empty() ? "" : c.diagnostics[0].message) << "\n" << o.result->text;
    syntax::EditOutcome undo = syntax::apply_edit(o.result->text, from_json(edit_to_json(syntax::replace_edit(o.result->undo))));
    ASSERT_TRUE(undo.ok()) << j;
    EXPECT_EQ(undo.result->text, text) << j;
  }
}

// The edits one after another, as a session makes them; then undone in reverse order.
TEST(EditJson, ASessionOfEditsUndoesToTheFirstByte) {
  std::string text = fixture();
  std::vector<std::string> undos;
  for (const char* j : {kEverything[0], kEverything[2], kEverything[4], kEverything[7], kEverything[10],
                        kEverything[11], kEverything[13], kEverything[15]}) {
    syntax::EditOutcome o = syntax::apply_edit(text, from_json(j));
    ASSERT_TRUE(o.ok()) << j << ": " << o.error.message;
    EXPECT_TRUE(check_text(o.result->text).ok()) << j;
    undos.push_back(edit_to_json(syntax::replace_edit(o.result->undo)));
    text = o.result->text;
  }
  for (auto it = undos.rbegin(); it != undos.rend(); ++it) {
    syntax::EditOutcome o = syntax::apply_edit(text, from_json(*it));
    ASSERT_TRUE(o.ok()) << *it;
    text = o.result->text;
  }
  EXPECT_EQ(text, fixture());
}

}  // namespace
}  // namespace spbd::program
