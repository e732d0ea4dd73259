// Projection: the sparse P_{a,z} (models whose dense projections would not fit) gives the
// products the dense one gives, on shared benchmarks with a dense-storage budget of 0 bytes.
#include "solve/exact/backup.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "support/models.hpp"

namespace ipomdpc::solve::exact {
namespace {

TEST(Projection, SparseStorageGivesTheDenseProducts) {
  for (const char* name : {"tiger.95.POMDP", "hallway.POMDP", "shuttle.95.POMDP"}) {
    SCOPED_TRACE(name);
    const ir::Model model = support::LoadModel(name);
    ASSERT_GT(model.num_states(), 0);
    const ir::Model* m = &model;
    const Projection dense(*m), sparse(*m, /*dense_bytes=*/0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-10, 10);
    Eigen::MatrixXd v(m->num_states(), 3);
    for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = u(rng);
    for (int a = 0; a < m->num_actions(); ++a)
      for (int z = 0; z < m->num_observations(); ++z) {
        EXPECT_EQ(dense.possible(a, z), sparse.possible(a, z));
        const Eigen::MatrixXd d = dense.Project(a, z, v), s = sparse.Project(a, z, v);
        ASSERT_EQ(d.rows(), s.rows());
        ASSERT_EQ(d.cols(), s.cols());
        EXPECT_LE((d - s).cwiseAbs().maxCoeff(), 1e-12) << "a " << a << " z " << z;
      }
  }
}

}  // namespace
}  // namespace ipomdpc::solve::exact
