#include "support/models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include "pipeline/load.hpp"

namespace ipomdpc::support {

ir::SparseMatrix Dense(int rows, int cols, std::initializer_list<double> entries) {
  ir::SparseMatrix m(rows, cols);
  std::vector<ir::Triplet> t;
  int i = 0;
  for (double x : entries) {
    if (x != 0.0) t.emplace_back(i / cols, i % cols, x);
    ++i;
  }
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

ir::Model Tiger95() {
  static const ir::Model tiger = [] {
    ir::Model m;
    m.name = "tiger.95";
    m.format = "pomdp";
    m.discount = 0.95;
    m.states = {"tiger-left", "tiger-right"};
    m.actions = {"listen", "open-left", "open-right"};
    m.observations = {"tiger-left", "tiger-right"};
    m.T = {Dense(2, 2, {1, 0, 0, 1}), Dense(2, 2, {.5, .5, .5, .5}), Dense(2, 2, {.5, .5, .5, .5})};
    m.O = {Dense(2, 2, {.85, .15, .15, .85}), Dense(2, 2, {.5, .5, .5, .5}), Dense(2, 2, {.5, .5, .5, .5})};
    m.R.resize(2, 3);
    m.R << -1, -100, 10,  //
        -1, 10, -100;
    m.start = Eigen::Vector2d(0.5, 0.5);
    return m;
  }();
  return tiger;
}

std::string ModelPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  if (name.size() > 7 && name.compare(name.size() - 7, 7, ".ipomdp") == 0)
    return std::string(IPOMDPC_SOURCE_DIR) + "/models/" + name;
  return std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/" + name;
}

ir::Model LoadModel(const std::string& name) {
  diag::Sink sink;
  auto m = pipeline::LoadModel(ModelPath(name), {}, sink);
  EXPECT_TRUE(m.ok()) << name << ": " << (m.ok() ? "" : diag::Render(m.error()));
  return m.ok() ? std::move(*m) : ir::Model{};
}

std::string CaseName(const std::string& model) {
  std::string s = model.substr(model.rfind('/') + 1);
  s = s.substr(0, s.rfind('.'));
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

double SetDistance(const core::ValueFunction& x, const core::ValueFunction& y) {
  auto one_way = [](const core::ValueFunction& p, const core::ValueFunction& q) {
    double worst = 0;
    for (const auto& a : p.vectors) {
      double best = 1e300;
      for (const auto& b : q.vectors) best = std::min(best, (a.values - b.values).cwiseAbs().maxCoeff());
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(one_way(x, y), one_way(y, x));
}

}  // namespace ipomdpc::support
