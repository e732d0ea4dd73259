#pragma once
// The grammar of the .ipomdp model language: the single source of truth for the parser
// (compiler/parse/ipomdp/parser.cpp includes this header; there is no generator step).
// docs/language.md renders the same grammar in EBNF; keep the two in step.
//
// PEGTL 3 rules. Every token rule eats the whitespace and comments after it, so rules compose
// without explicit spacing. Rules named `req_*` are the "must" points of the grammar: when one
// fails the parse stops with its error message (see ErrorMessage below), at the exact spot.

#include <tao/pegtl.hpp>

namespace ipomdpc::grammar {

namespace pegtl = tao::pegtl;
using pegtl::alnum;
using pegtl::alpha;
using pegtl::at;
using pegtl::digit;
using pegtl::eof;
using pegtl::eolf;
using pegtl::list;
using pegtl::not_at;
using pegtl::not_one;
using pegtl::one;
using pegtl::opt;
using pegtl::plus;
using pegtl::ranges;
using pegtl::seq;
using pegtl::sor;
using pegtl::space;
using pegtl::star;
using pegtl::string;
using pegtl::until;

// ---- Lexical structure -----------------------------------------------------------------------
// Comments run from '#' to the end of the line.
struct comment : seq<one<'#'>, until<eolf>> {};
struct ws : star<sor<space, comment>> {};

struct ident_first : ranges<'a', 'z', 'A', 'Z', '_'> {};
struct ident_other : ranges<'a', 'z', 'A', 'Z', '0', '9', '_'> {};
struct ident_chars : seq<ident_first, star<ident_other>> {};

template <typename Str>
struct kw : seq<Str, not_at<ident_other>, ws> {};
#define IPOMDPC_KW(name, text) \
  struct kw_##name : kw<TAO_PEGTL_STRING(text)> {}
IPOMDPC_KW(model, "model");
IPOMDPC_KW(discount, "discount");
IPOMDPC_KW(horizon, "horizon");
IPOMDPC_KW(param, "param");
IPOMDPC_KW(let, "let");
IPOMDPC_KW(in, "in");
IPOMDPC_KW(state, "state");
IPOMDPC_KW(bool_, "bool");
IPOMDPC_KW(label, "label");
IPOMDPC_KW(as, "as");
IPOMDPC_KW(agent, "agent");
IPOMDPC_KW(actions, "actions");
IPOMDPC_KW(prior, "prior");
IPOMDPC_KW(transition, "transition");
IPOMDPC_KW(observe, "observe");
IPOMDPC_KW(of, "of");
IPOMDPC_KW(reward, "reward");
IPOMDPC_KW(cost, "cost");
IPOMDPC_KW(start, "start");
IPOMDPC_KW(when, "when");
IPOMDPC_KW(otherwise, "otherwise");
IPOMDPC_KW(uniform, "uniform");
IPOMDPC_KW(and_, "and");
IPOMDPC_KW(or_, "or");
IPOMDPC_KW(not_, "not");
IPOMDPC_KW(true_, "true");
IPOMDPC_KW(false_, "false");
// Words with a meaning only inside a planner model (`model m plans { ... }`): not reserved, so
// they stay usable as names everywhere else.
IPOMDPC_KW(plans, "plans");
IPOMDPC_KW(rationality, "rationality");
IPOMDPC_KW(assume, "assume");
#undef IPOMDPC_KW

struct keyword
    : sor<kw_model, kw_discount, kw_horizon, kw_param, kw_let, kw_in, kw_state, kw_bool_, kw_label,
          kw_as, kw_agent, kw_actions, kw_prior, kw_transition, kw_observe, kw_of, kw_reward,
          kw_cost, kw_start, kw_when, kw_otherwise, kw_uniform, kw_and_, kw_or_, kw_not_,
          kw_true_, kw_false_> {};

// A name: an identifier that is not a keyword.
struct name : seq<not_at<keyword>, ident_chars> {};
struct name_tok : seq<name, ws> {};

// Numbers: 12, 0.85, 1e-3, 2.5E+2. A '.' must be followed by a digit, so "0..9" is 0 .. 9.
struct number : seq<plus<digit>, opt<one<'.'>, plus<digit>>,
                    opt<one<'e', 'E'>, opt<one<'+', '-'>>, plus<digit>>> {};
struct number_tok : seq<number, ws> {};

// Strings: "..." on one line, no escapes (they hold display names such as "tiger-left").
struct string_body : star<not_one<'"', '\n', '\r'>> {};
struct string_lit : seq<one<'"'>, string_body, one<'"'>, ws> {};

template <char... Cs>
struct sym : seq<string<Cs...>, ws> {};
struct lparen : sym<'('> {};
struct rparen : sym<')'> {};
struct lbrace : sym<'{'> {};
struct rbrace : sym<'}'> {};
struct lbracket : sym<'['> {};
struct rbracket : sym<']'> {};
struct comma : sym<','> {};
struct colon : seq<one<':'>, ws> {};
struct equals : seq<one<'='>, not_at<one<'='>>, ws> {};
struct arrow : sym<'-', '>'> {};
struct dotdot : sym<'.', '.'> {};

// ---- Expressions ------------------------------------------------------------------------------
struct expr;
struct req_expr;
struct req_rparen : seq<rparen> {};

struct true_lit : kw_true_ {};
struct false_lit : kw_false_ {};
struct call_args : opt<list<req_expr, comma>> {};
struct call : seq<name, ws, lparen, call_args, req_rparen> {};
// `x'` is the value of state factor x after the transition (in rewards).
struct next_ref : seq<name, one<'\''>, ws> {};
struct name_ref : seq<name, ws> {};
struct paren : seq<lparen, req_expr, req_rparen> {};
struct primary : sor<number_tok, true_lit, false_lit, call, next_ref, name_ref, paren> {};

struct neg_op : seq<one<'-'>, not_at<one<'>'>>, ws> {};
struct unary;
struct req_unary : seq<unary> {};
struct neg : seq<neg_op, req_unary> {};
struct unary : sor<neg, primary> {};

struct mul_op : seq<one<'*', '/'>, ws> {};
struct mul_expr : seq<unary, star<mul_op, req_unary>> {};
struct add_op : seq<sor<one<'+'>, seq<one<'-'>, not_at<one<'>'>>>>, ws> {};
struct req_mul_expr : seq<mul_expr> {};
struct add_expr : seq<mul_expr, star<add_op, req_mul_expr>> {};
struct cmp_op : seq<sor<string<'=', '='>, string<'!', '='>, string<'<', '='>, string<'>', '='>,
                        one<'<'>, seq<one<'>'>>>,
                    ws> {};
struct req_add_expr : seq<add_expr> {};
struct cmp_expr : seq<add_expr, opt<cmp_op, req_add_expr>> {};
struct not_expr;
struct req_not_expr : seq<not_expr> {};
struct not_op : kw_not_ {};
struct negation : seq<not_op, req_not_expr> {};
struct not_expr : sor<negation, cmp_expr> {};
struct and_op : kw_and_ {};
struct and_expr : seq<not_expr, star<and_op, req_not_expr>> {};
struct or_op : kw_or_ {};
struct req_and_expr : seq<and_expr> {};
struct or_expr : seq<and_expr, star<or_op, req_and_expr>> {};
struct expr : seq<or_expr> {};
struct req_expr : seq<expr> {};

// ---- Distributions and rules ------------------------------------------------------------------
// dist := 'uniform' | '{' value ':' probability, ... '}' | value
struct req_colon : seq<colon> {};
struct dist_entry : seq<expr, req_colon, req_expr> {};
struct req_rbrace : seq<rbrace> {};
struct dist_literal : seq<lbrace, list<dist_entry, comma>, opt<comma>, req_rbrace> {};
struct uniform : kw_uniform {};
struct dist : sor<uniform, dist_literal, expr> {};
struct req_dist : seq<dist> {};

// A rule block: cases tried together; exactly one must apply (checked by sema).
//   { when <condition> -> <body>  ...  otherwise -> <body> }
struct body;
struct rule_block;
struct req_arrow : seq<arrow> {};
struct req_body : seq<body> {};
struct condition : seq<expr> {};
struct req_condition : seq<condition> {};
struct when_rule : seq<kw_when, req_condition, req_arrow, req_body> {};
struct otherwise_rule : seq<kw_otherwise, req_arrow, req_body> {};
struct rule : sor<when_rule, otherwise_rule> {};
struct req_rule_end : seq<rbrace> {};
struct rule_block : seq<lbrace, at<sor<kw_when, kw_otherwise>>, plus<rule>, req_rule_end> {};
struct body : sor<rule_block, dist> {};
// After a declaration's head: either a block of cases or '=' and one distribution.
struct definition : sor<rule_block, seq<equals, req_dist>> {};
struct req_definition : seq<definition> {};

// ---- Declarations -----------------------------------------------------------------------------
struct req_name : seq<name_tok> {};
struct req_equals : seq<equals> {};
struct req_string : seq<string_lit> {};

struct model_decl : seq<kw_model, req_name> {};
struct discount_decl : seq<kw_discount, req_expr> {};
struct horizon_decl : seq<kw_horizon, req_expr> {};

// param name = default [in [lo, hi]]
struct req_lbracket : seq<lbracket> {};
struct req_comma : seq<comma> {};
struct req_rbracket : seq<rbracket> {};
struct param_range : seq<kw_in, req_lbracket, req_expr, req_comma, req_expr, req_rbracket> {};
struct param_decl : seq<kw_param, req_name, req_equals, req_expr, opt<param_range>> {};
struct let_decl : seq<kw_let, req_name, req_equals, req_expr> {};

// state name : bool | lo..hi | {a, b as "display-b", ...}  [label "prefix"]
struct value_decl : seq<name_tok, opt<kw_as, req_string>> {};
struct req_value_decl : seq<value_decl> {};
struct enum_type : seq<lbrace, list<req_value_decl, comma>, req_rbrace> {};
struct bool_type : kw_bool_ {};
struct req_dotdot : seq<dotdot> {};
struct range_type : seq<add_expr, req_dotdot, req_add_expr> {};
struct factor_type : sor<bool_type, enum_type, range_type> {};
struct req_factor_type : seq<factor_type> {};
struct req_colon_type : seq<colon> {};
struct factor_label : seq<kw_label, req_string> {};
struct state_decl : seq<kw_state, req_name, req_colon_type, req_factor_type, opt<factor_label>> {};

// agent name { actions a, b  model m [prior p] <definition> ... }
// A model that plans instead of a table (an intentional model, docs/language.md section 4):
//   model m [prior p] plans { reward <definition>  rationality <expr>  assume <agent> <dist>
//                             discount <expr>  observe a, b }
struct actions_decl : seq<kw_actions, list<req_value_decl, comma>> {};
struct req_lbrace : seq<lbrace> {};
struct model_prior : seq<kw_prior, req_expr> {};
struct planner_reward : seq<kw_reward, req_definition> {};
struct planner_rationality : seq<kw_rationality, req_expr> {};
struct planner_assume : seq<kw_assume, req_name, req_dist> {};
struct planner_discount : seq<kw_discount, req_expr> {};
struct planner_observe : seq<kw_observe, list<name_tok, comma>> {};
struct planner_item
    : sor<planner_reward, planner_rationality, planner_assume, planner_discount, planner_observe> {};
struct req_planner_end : seq<rbrace> {};
struct planner : seq<kw_plans, req_lbrace, star<planner_item>, req_planner_end> {};
struct human_model : seq<kw_model, req_name, opt<model_prior>, sor<planner, req_definition>> {};
struct agent_item : sor<actions_decl, human_model> {};
struct req_agent_end : seq<rbrace> {};
struct agent_decl : seq<kw_agent, req_name, req_lbrace, star<agent_item>, req_agent_end> {};

struct transition_decl : seq<kw_transition, req_name, req_definition> {};

// observe a, b, c             exact copies of state factors (or of the human's action)
// observe z of x <definition> a noisy estimate of x, distribution over x's values
struct noisy_observe : seq<name_tok, kw_of, req_name, req_definition> {};
struct exact_observe : list<name_tok, comma> {};
struct req_observed : sor<noisy_observe, exact_observe> {};
struct observe_decl : seq<kw_observe, req_observed> {};

struct reward_kind : sor<kw_reward, kw_cost> {};
struct reward_decl : seq<reward_kind, req_name, req_definition> {};
struct start_decl : seq<kw_start, req_name, req_equals, req_dist> {};

struct declaration
    : sor<model_decl, discount_decl, horizon_decl, param_decl, let_decl, state_decl, agent_decl,
          transition_decl, observe_decl, reward_decl, start_decl> {};
struct req_declaration_or_end : sor<declaration, eof> {};
struct file : seq<ws, star<declaration>, req_declaration_or_end> {};

// ---- Error messages for the "must" points ------------------------------------------------------
template <typename Rule>
inline constexpr const char* kErrorMessage = nullptr;
#define IPOMDPC_ERR(rule, text) \
  template <>                   \
  inline constexpr const char* kErrorMessage<rule> = text
IPOMDPC_ERR(req_expr, "expected an expression");
IPOMDPC_ERR(req_unary, "expected an expression");
IPOMDPC_ERR(req_mul_expr, "expected an expression");
IPOMDPC_ERR(req_add_expr, "expected an expression");
IPOMDPC_ERR(req_not_expr, "expected an expression");
IPOMDPC_ERR(req_and_expr, "expected an expression");
IPOMDPC_ERR(req_rparen, "expected ')'");
IPOMDPC_ERR(req_colon, "expected ':' between a value and its probability");
IPOMDPC_ERR(req_rbrace, "expected ',' or '}'");
IPOMDPC_ERR(req_dist, "expected a distribution ('uniform', '{value: probability, ...}' or a value)");
IPOMDPC_ERR(req_arrow, "expected '->'");
IPOMDPC_ERR(req_body, "expected a distribution or a '{' block of cases after '->'");
IPOMDPC_ERR(req_condition, "expected a condition");
IPOMDPC_ERR(req_rule_end, "expected 'when', 'otherwise' or '}'");
IPOMDPC_ERR(req_definition,
            "expected '{' with 'when'/'otherwise' cases, or '=' and a distribution (or, for a model, 'plans')");
IPOMDPC_ERR(req_name, "expected a name");
IPOMDPC_ERR(req_equals, "expected '='");
IPOMDPC_ERR(req_string, "expected a string in double quotes");
IPOMDPC_ERR(req_lbracket, "expected '['");
IPOMDPC_ERR(req_comma, "expected ','");
IPOMDPC_ERR(req_rbracket, "expected ']'");
IPOMDPC_ERR(req_value_decl, "expected a value name");
IPOMDPC_ERR(req_dotdot, "expected '..' in an integer range such as 0..9");
IPOMDPC_ERR(req_factor_type, "expected a type: 'bool', an integer range such as 0..9, or '{a, b, ...}'");
IPOMDPC_ERR(req_colon_type, "expected ':' and a type");
IPOMDPC_ERR(req_agent_end, "expected 'actions', 'model' or '}'");
IPOMDPC_ERR(req_planner_end, "expected 'reward', 'rationality', 'assume', 'discount', 'observe' or '}'");
IPOMDPC_ERR(req_lbrace, "expected '{'");
IPOMDPC_ERR(req_observed, "expected the names of observed factors, or 'name of factor'");
IPOMDPC_ERR(req_declaration_or_end,
            "expected a declaration (model, discount, horizon, param, let, state, agent, transition, "
            "observe, reward, cost, start)");
#undef IPOMDPC_ERR

struct Errors {
  template <typename Rule>
  static constexpr const char* message = kErrorMessage<Rule>;
};
template <typename Rule>
using Control = pegtl::must_if<Errors, pegtl::normal, false>::control<Rule>;

}  // namespace ipomdpc::grammar
