// libFuzzer target: APPL's two XML formats on arbitrary bytes, each input read both ways: as a
// POMDPX model (parse/pomdpx) and as a SARSOP .policy for tiger (policy/sarsop_policy; a
// POMDPX file fails at its root element there, cheaply). Either reader must give a model that
// passes ir::Validate (vectors of the model's size and actions) or one rendered error with a
// location; no crash, no hang, no sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "parse/pomdpx/reader.hpp"
#include "policy/sarsop_policy.hpp"

namespace {
// Tiger as POMDPX (the shared benchmarks' Tiger.pomdpx, shortened).
constexpr char kTiger[] = R"(<?xml version="1.0"?>
<pomdpx version="1.0" id="tiger">
<Discount>0.95</Discount>
<Variable>
<StateVar vnamePrev="s0" vnameCurr="s1"><ValueEnum>left right</ValueEnum></StateVar>
<ObsVar vname="o"><ValueEnum>hl hr</ValueEnum></ObsVar>
<ActionVar vname="a"><ValueEnum>listen ol or</ValueEnum></ActionVar>
<RewardVar vname="r"/>
</Variable>
<InitialStateBelief><CondProb><Var>s0</Var><Parent>null</Parent>
<Parameter><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>
<StateTransitionFunction><CondProb><Var>s1</Var><Parent>a s0</Parent><Parameter>
<Entry><Instance>listen - -</Instance><ProbTable>identity</ProbTable></Entry>
<Entry><Instance>ol * -</Instance><ProbTable>uniform</ProbTable></Entry>
<Entry><Instance>or * -</Instance><ProbTable>uniform</ProbTable></Entry>
</Parameter></CondProb></StateTransitionFunction>
<ObsFunction><CondProb><Var>o</Var><Parent>a s1</Parent><Parameter>
<Entry><Instance>listen - -</Instance><ProbTable>0.85 0.15 0.15 0.85</ProbTable></Entry>
<Entry><Instance>ol * -</Instance><ProbTable>uniform</ProbTable></Entry>
<Entry><Instance>or * -</Instance><ProbTable>uniform</ProbTable></Entry>
</Parameter></CondProb></ObsFunction>
<RewardFunction><Func><Var>r</Var><Parent>a s0</Parent><Parameter>
<Entry><Instance>listen *</Instance><ValueTable>-1</ValueTable></Entry>
<Entry><Instance>ol -</Instance><ValueTable>-100 10</ValueTable></Entry>
<Entry><Instance>or -</Instance><ValueTable>10 -100</ValueTable></Entry>
</Parameter></Func></RewardFunction>
</pomdpx>
)";

void MustRender(const ipomdpc::diag::Diagnostic& d) {
  if (ipomdpc::diag::Render(d).find("error: ") == std::string::npos) std::abort();
}

const ipomdpc::ir::Model& Tiger() {
  static const ipomdpc::ir::Model m = [] {
    ipomdpc::diag::Sink sink;
    auto r = ipomdpc::parse::ParsePomdpx(std::make_shared<ipomdpc::diag::SourceFile>("tiger.pomdpx", kTiger), {}, sink);
    if (!r) std::abort();
    return *r;
  }();
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ipomdpc;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ir::Model& tiger = Tiger();
  {
    diag::Sink sink;
    // As a user with --max-memory 1MB (as fuzz_cassandra): declared sizes past it are an error
    // before anything is allocated, and every input stays cheap.
    parse::PomdpxOptions opts;
    opts.max_memory = uint64_t{1} << 20;
    auto model = parse::ParsePomdpx(std::make_shared<diag::SourceFile>("fuzz.pomdpx", text), opts, sink);
    if (!model) {
      MustRender(model.error());
    } else {
      diag::Sink vsink;
      if (!ir::Validate(*model, {}, vsink)) std::abort();  // the reader must only return valid models
    }
  }
  auto vf = policy::ReadSarsopPolicy(std::make_shared<diag::SourceFile>("fuzz.policy", text), tiger);
  if (!vf) {
    MustRender(vf.error());
  } else {
    for (const auto& v : vf->vectors)
      if (v.values.size() != tiger.num_states() || v.action < 0 || v.action >= tiger.num_actions()) std::abort();
  }
  return 0;
}
