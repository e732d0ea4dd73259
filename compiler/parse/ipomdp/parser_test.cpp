#include "parse/ipomdp/parser.hpp"

#include <gtest/gtest.h>

namespace ipomdpc::parse::ipomdp {
namespace {

diag::Expected<ast::File> ParseText(const std::string& text) {
  return Parse(std::make_shared<const diag::SourceFile>("t.ipomdp", text));
}

std::string ErrorOf(const std::string& text) {
  auto f = ParseText(text);
  EXPECT_FALSE(f.ok());
  return f.ok() ? "" : diag::Render(f.error());
}

TEST(IpomdpParser, DeclarationsAndExpressions) {
  auto f = ParseText(
      "model m  # comment\n"
      "discount 0.9\n"
      "param p = 0.25 in [0, 1]\n"
      "state x : 0..9 label \"level\"\n"
      "state t : {left as \"tiger-left\", right}\n"
      "agent robot { actions a, b as \"bee\" }\n"
      "agent human { actions u, v model m1 prior 0.5 = uniform model m2 prior 0.5 { when x >= 3 and not (t "
      "== left) -> u otherwise -> {u: p, v: 1 - p} } }\n"
      "transition x { when robot == a -> clamp(x + 1) otherwise -> x }\n"
      "observe human, x\n"
      "observe heard of t = {left: 0.85, right: 0.15}\n"
      "cost c { when x' > 2 * 3 - 1 -> 1e-3 }\n"
      "start x = 0\n");
  ASSERT_TRUE(f.ok()) << diag::Render(f.error());
  EXPECT_EQ(f->model_name->text, "m");
  ASSERT_EQ(f->params.size(), 1u);
  EXPECT_EQ(f->params[0].value->number, 0.25);
  ASSERT_TRUE(f->params[0].hi);
  ASSERT_EQ(f->factors.size(), 2u);
  EXPECT_EQ(*f->factors[0].label, "level");
  EXPECT_EQ(*f->factors[1].values[0].display, "tiger-left");
  ASSERT_EQ(f->agents.size(), 2u);
  EXPECT_EQ(*f->agents[0].actions[1].display, "bee");
  ASSERT_EQ(f->agents[1].models.size(), 2u);
  const ast::Body& pol = f->agents[1].models[1].policy;
  ASSERT_TRUE(pol.is_block);
  ASSERT_EQ(pol.rules.size(), 2u);
  EXPECT_EQ(pol.rules[0].condition->text, "x >= 3 and not (t == left)");
  EXPECT_EQ(pol.rules[0].condition->op, "and");
  EXPECT_FALSE(pol.rules[1].condition);
  EXPECT_EQ(pol.rules[1].body.dist.entries.size(), 2u);
  ASSERT_EQ(f->observes.size(), 3u);
  EXPECT_TRUE(f->observes[2].of.has_value());
  ASSERT_EQ(f->rewards.size(), 1u);
  EXPECT_TRUE(f->rewards[0].is_cost);
  const ast::Expr& cond = *f->rewards[0].body.rules[0].condition;
  EXPECT_EQ(cond.op, ">");
  EXPECT_EQ(cond.args[0]->kind, ast::Expr::Kind::kNextName);
  // 2 * 3 - 1 parses as (2 * 3) - 1.
  EXPECT_EQ(cond.args[1]->op, "-");
  EXPECT_EQ(cond.args[1]->args[0]->op, "*");
  EXPECT_EQ(cond.text, "x' > 2 * 3 - 1");
}

TEST(IpomdpParser, ErrorsPointAtTheSpot) {
  EXPECT_EQ(ErrorOf("model m\ndiscount\n"), "t.ipomdp:3:1: error: expected an expression\n\n^\n");
  EXPECT_EQ(ErrorOf("state x : 0..\n"), "t.ipomdp:2:1: error: expected an expression\n\n^\n");
  EXPECT_EQ(ErrorOf("state x 0..9\n"),
            "t.ipomdp:1:9: error: expected ':' and a type\nstate x 0..9\n        ^\n");
  EXPECT_EQ(ErrorOf("transition x { when a -> 1 when b 2 }\n"),
            "t.ipomdp:1:35: error: expected '->'\ntransition x { when a -> 1 when b 2 }\n                    "
            "              ^\n");
  EXPECT_EQ(ErrorOf("start x = {a: 0.5, b 0.5}\n"),
            "t.ipomdp:1:22: error: expected ':' between a value and its probability\n"
            "start x = {a: 0.5, b 0.5}\n                     ^\n");
  EXPECT_EQ(
      ErrorOf("discount 0.9\nbogus 1\n"),
      "t.ipomdp:2:1: error: expected a declaration (model, discount, horizon, param, let, state, agent, "
      "transition, observe, reward, cost, start)\nbogus 1\n^\n");
  EXPECT_EQ(ErrorOf("discount 0.9\ndiscount 0.8\n"),
            "t.ipomdp:2:1: error: duplicate 'discount' declaration\ndiscount 0.8\n^\n"
            "t.ipomdp:1:1: note: first declared here\ndiscount 0.9\n^\n");
  EXPECT_EQ(ErrorOf("param state = 1\n"), "t.ipomdp:1:7: error: expected a name\nparam state = 1\n      ^\n");
  EXPECT_EQ(ErrorOf("state x : bool label level\n"),
            "t.ipomdp:1:22: error: expected a string in double quotes\nstate x : bool label level\n"
            "                     ^\n");
  EXPECT_EQ(ErrorOf(std::string("model m\n\0x", 10)),
            "t.ipomdp:2:1: error: this is not a text file (it has a NUL byte)\n?x\n^\n");
}

// A missing '}' is found only at the next declaration: the error names the block left open (the
// innermost; braces in comments and strings do not count) and a note points at its '{'.
TEST(IpomdpParser, UnclosedBlockIsNamed) {
  EXPECT_EQ(ErrorOf("agent human {\n  actions a, b # {\n  model m\n  {\n    when x -> a\nstart x = a\n"),
            "t.ipomdp:6:1: error: expected 'when', 'otherwise' or '}'; the '{' of 'model m' is not closed\n"
            "start x = a\n^\n"
            "t.ipomdp:4:3: note: the block opened here\n  {\n  ^\n");
  // A '}' inside a string does not close the block.
  EXPECT_EQ(ErrorOf("state x : bool label \"}\"\nagent robot {\n  actions go\nreward r { when x -> 1 }\n"),
            "t.ipomdp:4:1: error: expected 'actions', 'model' or '}'; the '{' of 'agent robot' is not closed\n"
            "reward r { when x -> 1 }\n^\n"
            "t.ipomdp:2:13: note: the block opened here\nagent robot {\n            ^\n");
  // Not at a declaration: the grammar's message alone.
  EXPECT_EQ(ErrorOf("transition x { when a -> 1 when b 2 }\n").substr(0, 36), "t.ipomdp:1:35: error: expected '->'\n");
}

TEST(IpomdpParser, NumberWithoutLeadingDigitSaysHowToWriteIt) {
  EXPECT_EQ(ErrorOf("discount .95\n"),
            "t.ipomdp:1:10: error: a number needs a digit before its decimal point: write 0.95\n"
            "discount .95\n         ^\n");
  EXPECT_EQ(ErrorOf("start x = {a: 0.5, b: .5e-1}\n").substr(0, 91),
            "t.ipomdp:1:23: error: a number needs a digit before its decimal point: write 0.5e-1\n"
            "start x");
}

TEST(IpomdpParser, DeepNestingIsAnErrorNotACrash) {
  std::string deep = "discount " + std::string(100000, '(') + "1" + std::string(100000, ')') + "\n";
  EXPECT_EQ(ErrorOf(deep).substr(0, 55), "t.ipomdp:1:210: error: nesting deeper than 200 levels\n.");
  std::string minus = "discount " + std::string(100000, '-') + "1\n";
  EXPECT_EQ(ErrorOf(minus).substr(0, 55), "t.ipomdp:1:210: error: nesting deeper than 200 levels\n.");
  // Long flat chains are fine.
  std::string sum = "discount 0";
  for (int i = 0; i < 150; ++i) sum += " + (0)";
  EXPECT_TRUE(ParseText(sum).ok());
}

TEST(IpomdpParser, ByteOrderMarkAndCrlf) {
  auto f = ParseText("\xEF\xBB\xBFmodel m\r\ndiscount 0.5 # c\r\nstate x : 0..3\r\n");
  ASSERT_TRUE(f.ok()) << diag::Render(f.error());
  EXPECT_EQ(f->factors[0].name.loc.offset, 36u);  // 3 (BOM) + 9 + 18 + 6
  EXPECT_EQ(f->discount->text, "0.5");
  EXPECT_EQ(ErrorOf("\xEF\xBB\xBFmodel\r\n"), "t.ipomdp:2:1: error: expected a name\n\n^\n");
}

// Form feeds and vertical tabs are spacing too: an operator's and an expression's text leave
// them out (a "==\f" operator crashed sema, fuzz_ipomdp_sema).
TEST(IpomdpParser, TextsLeaveOutEverySpacing) {
  auto f = ParseText("discount 1 ==\f\v 1\f\v\nhorizon 2 *\v 3\f");
  ASSERT_TRUE(f.ok()) << diag::Render(f.error());
  EXPECT_EQ(f->discount->op, "==");
  EXPECT_EQ(f->discount->text, "1 ==\f\v 1");
  EXPECT_EQ(f->horizon->op, "*");
  EXPECT_EQ(f->horizon->text, "2 *\v 3");
}

TEST(IpomdpParser, EmptyFileIsEmptyModel) {
  auto f = ParseText("  # nothing\n");
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f->factors.empty());
}

}  // namespace
}  // namespace ipomdpc::parse::ipomdp
