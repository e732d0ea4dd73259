#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "emit/golden_check.hpp"
#include "emit/graph_emitters.hpp"
#include "emit/header_emitter.hpp"
#include "emit/names.hpp"
#include "emit/table_layout.hpp"
#include "ipomdp/table.hpp"
#include "support/models.hpp"

namespace ipomdpc::emit {
namespace {

TEST(Names, Sanitized) {
  EXPECT_EQ(Identifier("tiger.95"), "tiger_95");
  EXPECT_EQ(Identifier("open-left"), "open_left");
  EXPECT_EQ(Identifier("0", "o"), "o0");
  EXPECT_EQ(Identifier("int"), "int_");
  EXPECT_EQ(Identifier("_Foo"), "_Foo_");
  EXPECT_EQ(Identifier("a  b"), "a_b");
  EXPECT_EQ(Identifier(""), "n");
  EXPECT_EQ(UniqueIdentifiers({"a-b", "a.b", "a_b"}, "x"), (std::vector<std::string>{"a_b", "a_b_2", "a_b_3"}));
  EXPECT_EQ(NamespaceFor("tiger.95", ""), "tiger_95");
  EXPECT_EQ(NamespaceFor("m", "robot::policy"), "robot::policy");
  EXPECT_EQ(IncludeGuard("robot::policy", "HPP"), "IPOMDPC_GENERATED_ROBOT_POLICY_HPP_");
}

TEST(TableLayout, BitsFor) {
  EXPECT_EQ(BitsFor(1), 1u);
  EXPECT_EQ(BitsFor(2), 1u);
  EXPECT_EQ(BitsFor(3), 2u);
  EXPECT_EQ(BitsFor(256), 8u);
  EXPECT_EQ(BitsFor(257), 9u);
}

// The emitter packs, the runtime unpacks: two implementations that must agree.
TEST(TableLayout, PackedRoundTripsThroughRuntimeReader) {
  std::mt19937 rng(7);
  for (unsigned bits : {1u, 3u, 5u, 7u, 9u, 12u, 17u, 24u}) {
    std::vector<uint64_t> v(1000);
    for (auto& x : v) x = rng() & ((uint64_t{1} << bits) - 1);
    Table t = LayOut(v, bits, Layout::kPacked);
    ASSERT_TRUE(t.packed);
    std::vector<uint8_t> bytes(t.elements.begin(), t.elements.end());
    EXPECT_EQ(t.bytes(), ipomdp::table_bytes(1000, bits));
    for (uint32_t i = 0; i < v.size(); ++i) {
      uint32_t got = 0;
      switch (bits) {
        case 1: got = ipomdp::table_read<1>(bytes.data(), i); break;
        case 3: got = ipomdp::table_read<3>(bytes.data(), i); break;
        case 5: got = ipomdp::table_read<5>(bytes.data(), i); break;
        case 7: got = ipomdp::table_read<7>(bytes.data(), i); break;
        case 9: got = ipomdp::table_read<9>(bytes.data(), i); break;
        case 12: got = ipomdp::table_read<12>(bytes.data(), i); break;
        case 17: got = ipomdp::table_read<17>(bytes.data(), i); break;
        case 24: got = ipomdp::table_read<24>(bytes.data(), i); break;
      }
      ASSERT_EQ(got, v[i]) << "bits " << bits << " index " << i;
    }
  }
}

// 2-D successor tables: every layout read back by ipomdp::table_read_rows at the emitted stride.
template <unsigned Bits, uint32_t RowBits>
void ExpectRowsRoundTrip(const std::vector<uint64_t>& v, const Table& t, uint32_t cols) {
  ASSERT_EQ(t.row_bits, RowBits);
  std::vector<uint8_t> bytes(t.elements.begin(), t.elements.end());
  EXPECT_EQ(t.bytes(), ipomdp::table_bytes_rows(static_cast<uint32_t>(v.size() / cols), cols, Bits, RowBits));
  for (uint32_t i = 0; i < v.size(); ++i)
    ASSERT_EQ((ipomdp::table_read_rows<Bits, RowBits>(bytes.data(), i / cols, i % cols)), v[i]) << "entry " << i;
}

TEST(TableLayout, RowsRoundTripThroughRuntimeReader) {
  std::mt19937 rng(11);
  auto values = [&](size_t n, unsigned bits) {
    std::vector<uint64_t> v(n);
    for (auto& x : v) x = rng() & ((uint64_t{1} << bits) - 1);
    return v;
  };
  auto v3 = values(7 * 5, 3);  // 7 rows of 5 entries of 3 bits: 15 bits a row
  ExpectRowsRoundTrip<3, 15>(v3, LayOutRows(v3, 5, 3, Layout::kPacked, 0), 5);
  ExpectRowsRoundTrip<3, 16>(v3, LayOutRows(v3, 5, 3, Layout::kRows, 0), 5);
  auto v9 = values(300 * 64, 9);
  ExpectRowsRoundTrip<9, 576>(v9, LayOutRows(v9, 64, 9, Layout::kRows, 0), 64);
  auto v17 = values(40 * 3, 17);
  ExpectRowsRoundTrip<17, 51>(v17, LayOutRows(v17, 3, 17, Layout::kPacked, 0), 3);
  ExpectRowsRoundTrip<17, 56>(v17, LayOutRows(v17, 3, 17, Layout::kRows, 0), 3);
}

// kAuto: the fastest layout within 1.2 x the information bound + kFixedHeaderBytes.
TEST(TableLayout, AutoRowsStayWithinTheBound) {
  auto check = [](int nodes, int obs, bool packed, bool byte_rows) {
    std::vector<uint64_t> v(static_cast<size_t>(nodes) * obs, static_cast<uint64_t>(nodes - 1));
    const double bound = InformationBoundBytes(nodes, obs);
    Table t = LayOutRows(v, static_cast<uint64_t>(obs), BitsFor(static_cast<uint64_t>(nodes)), Layout::kAuto, bound);
    EXPECT_LE(static_cast<double>(t.bytes()), 1.2 * bound + kFixedHeaderBytes) << nodes << " x " << obs;
    EXPECT_EQ(t.packed, packed) << nodes << " x " << obs;
    EXPECT_EQ(t.byte_rows, byte_rows) << nodes << " x " << obs;
  };
  check(5, 2, false, false);     // tiger: 10 plain bytes, bound 3.75
  check(300, 64, true, true);    // 9-bit rows of 576 bits: plain uint16 would be 1.78 x
  check(300, 3, true, true);     // 27 -> 32 bits a row: 1.185 x
  check(300, 2, true, false);    // 18 -> 24 bits would be 1.33 x: contiguous
  check(256, 10, false, false);  // 8 bits: plain is the bound
  check(2, 40, true, true);      // victim_search: 40 bits a row
}

TEST(TableLayout, AutoPacksOnlyWhenSmaller) {
  std::vector<uint64_t> v(100, 3);
  EXPECT_TRUE(LayOut(v, 3, Layout::kAuto).packed);
  EXPECT_FALSE(LayOut(v, 8, Layout::kAuto).packed);
  EXPECT_FALSE(LayOut(v, 3, Layout::kAligned).packed);
  EXPECT_FALSE(LayOut({1}, 3, Layout::kAuto).packed);  // 1 byte aligned < 1 + 3 padding packed
  EXPECT_EQ(LayOut(v, 12, Layout::kAuto).bytes(), 150u + 3u);
}

// tiger.95 (tests/support) with a 3-node graph.
struct Fixture {
  ir::Model m = support::Tiger95();
  core::PolicyGraph g;
  Fixture() {
    g.num_observations = 2;
    g.start = 0;
    g.action = {0, 2, 1};
    g.next = {1, 2, 0, 0, 0, 0};
  }
  Artifact artifact(Format = Format::kCpp) const {
    Artifact a;
    a.model = &m;
    a.graph = &g;
    a.certified_value = 19.25;
    a.options.compiler_version = "9.9.9";
    a.options.solver = "incprune";
    a.options.options_text = "solver=incprune\n";
    return a;
  }
};

TEST(HeaderEmitter, CppHasTheContract) {
  Fixture f;
  auto out = EmitCpp(f.artifact());
  ASSERT_TRUE(out.ok()) << out.error().message;
  const std::string& s = *out;
  EXPECT_EQ(s.rfind("// Generated by ipomdpc from model 'tiger.95'; do not edit.\n", 0), 0u);
  EXPECT_NE(s.find("#ifndef IPOMDPC_GENERATED_TIGER_95_HPP_"), std::string::npos);
  EXPECT_NE(s.find("namespace tiger_95 {"), std::string::npos);
  EXPECT_NE(s.find("enum class Action : std::uint8_t {\n  listen = 0,\n  open_left = 1,  // open-left\n"), std::string::npos);
  EXPECT_NE(s.find("inline constexpr double kCertifiedValue = 19.25;"), std::string::npos);
  EXPECT_NE(s.find("kModelHash[] = \"" + InputHash(f.artifact()) + "\""), std::string::npos);
  // 3 nodes: 2 bits/entry, 6 entries: plain uint8 (6 bytes) is within 1.2 x the bound (1.5 bytes)
  // + the fixed 16, and faster than packed.
  EXPECT_NE(s.find("static_assert(sizeof(kNextTable) == 6"), std::string::npos) << s;
  EXPECT_NE(s.find("static constexpr std::uint32_t next_row_bits = 16;"), std::string::npos) << s;
  EXPECT_EQ(s.find("/work"), std::string::npos);  // no absolute paths
  // Deterministic.
  EXPECT_EQ(*EmitCpp(f.artifact()), s);
}

// An evaluation cut by the time limit: its interval's lower end is stated as a certified lower
// bound, never as the exact value.
TEST(HeaderEmitter, CutEvaluationGivesALabelledLowerBound) {
  Fixture f;
  Artifact a = f.artifact();
  a.certified_value.reset();
  a.certified_value_bounds = std::make_pair(19.0, 19.5);
  a.complete = false;
  a.cut_by = "the time limit";
  auto cpp = EmitCpp(a);
  ASSERT_TRUE(cpp.ok()) << cpp.error().message;
  EXPECT_NE(cpp->find("//   certified value: at least 19 (CERTIFIED LOWER BOUND, not exact: the iterative evaluation of "
                      "this graph was cut by the time limit; its value at the start belief lies in [19, 19.5])"),
            std::string::npos)
      << *cpp;
  EXPECT_NE(cpp->find("inline constexpr double kCertifiedLowerBound = 19;"), std::string::npos);
  EXPECT_EQ(cpp->find("kCertifiedValue"), std::string::npos);
  auto c = EmitC(a);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_NE(c->find("_CERTIFIED_LOWER_BOUND 19 "), std::string::npos) << *c;
  EXPECT_EQ(c->find("_CERTIFIED_VALUE "), std::string::npos);
  auto json = EmitJson(a);
  ASSERT_TRUE(json.ok());
  EXPECT_NE(json->find("\"certified_value_bounds\""), std::string::npos);
}

TEST(HeaderEmitter, HashCoversOptions) {
  Fixture f;
  Artifact a = f.artifact(), b = f.artifact();
  b.options.options_text = "solver=witness\n";
  EXPECT_NE(InputHash(a), InputHash(b));
  EXPECT_EQ(InputHash(a).size(), 64u);
}

TEST(HeaderEmitter, RejectsBadGraphs) {
  Fixture f;
  f.g.next[3] = 7;
  EXPECT_FALSE(EmitCpp(f.artifact()).ok());
  Fixture h;
  Artifact a = h.artifact();
  a.options.safe_action = 3;
  EXPECT_FALSE(EmitC(a).ok());
}

TEST(HeaderEmitter, FactoredObservationEncoding) {
  Fixture f;
  f.m.structure = ir::Structure{};
  f.m.structure->observation_factors = {{"side", {"left", "right"}}};
  auto out = EmitCpp(f.artifact());
  ASSERT_TRUE(out.ok());
  EXPECT_NE(out->find("constexpr Observation encode_observation(observation_factors::side f0)"), std::string::npos) << *out;
}

TEST(GraphEmitters, JsonAndDot) {
  Fixture f;
  auto json = EmitJson(f.artifact());
  ASSERT_TRUE(json.ok());
  EXPECT_NE(json->find("\"format\": \"ipomdpc-policy-graph\""), std::string::npos);
  EXPECT_NE(json->find("\"next\": [\n        1,\n        2\n      ]"), std::string::npos) << *json;
  auto dot = EmitDot(f.artifact());
  ASSERT_TRUE(dot.ok());
  EXPECT_NE(dot->find("n0 -> n1 [label=\"tiger-left\"];"), std::string::npos) << *dot;
  EXPECT_NE(dot->find("n1 -> n0 [label=\"*\"];"), std::string::npos) << *dot;
}

TEST(GoldenCheck, ToleranceForValuesExactForTables) {
  auto golden = std::make_shared<diag::SourceFile>("g.hpp", "x = 19.25;  // value 19.25\nT[3] = {1, 2, 3};\n");
  EXPECT_FALSE(CheckAgainstGolden("x = 19.2500000001;  // value 19.25\nT[3] = {1, 2, 3};\n", golden));
  auto d = CheckAgainstGolden("x = 19.26;  // value 19.25\nT[3] = {1, 2, 3};\n", golden);
  ASSERT_TRUE(d);
  EXPECT_EQ(diag::Render(*d),
            "g.hpp:1:5: error: value 19.26 differs from the golden 19.25 by more than the tolerance\n"
            "x = 19.25;  // value 19.25\n"
            "    ^\n");
  auto e = CheckAgainstGolden("x = 19.25;  // value 19.25\nT[3] = {1, 3, 3};\n", golden);
  ASSERT_TRUE(e);
  EXPECT_NE(e->message.find("'3' where the golden file has '2'"), std::string::npos) << e->message;
  EXPECT_TRUE(CheckAgainstGolden("x = 19.25;  // value 19.25\n", golden));
}


// Writes the fixture's emitted headers when asked (IPOMDPC_EMIT_TEST_DUMP=dir), for eyeballing.
TEST(HeaderEmitter, DumpWhenAsked) {
  const char* dir = std::getenv("IPOMDPC_EMIT_TEST_DUMP");
  if (!dir) GTEST_SKIP();
  Fixture f;
  auto a = f.artifact();
  ASSERT_FALSE(diag::WriteFileAtomically(std::string(dir) + "/tiger.hpp", *EmitCpp(a)));
  ASSERT_FALSE(diag::WriteFileAtomically(std::string(dir) + "/tiger.h", *EmitC(a)));
  ASSERT_FALSE(diag::WriteFileAtomically(std::string(dir) + "/tiger.json", *EmitJson(a)));
  ASSERT_FALSE(diag::WriteFileAtomically(std::string(dir) + "/tiger.dot", *EmitDot(a)));
}

}  // namespace
}  // namespace ipomdpc::emit
