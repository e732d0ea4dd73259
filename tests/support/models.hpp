#pragma once
// Test models: tiger.95 built by hand (independent of the parsers), and every other model read
// the way `ipomdpc` reads it (pipeline::LoadModel).

#include <initializer_list>
#include <string>

#include "core/value_function.hpp"
#include "ir/model.hpp"

namespace ipomdpc::support {

/// A sparse matrix from its dense entries in row-major order (zeros left out).
ir::SparseMatrix Dense(int rows, int cols, std::initializer_list<double> entries);

/// Cassandra's tiger.95 (../shared/benchmarks/pomdp/tiger.95.POMDP), transcribed: states
/// tiger-left/right, actions listen/open-left/open-right, discount 0.95, b0 uniform. Its exact
/// V(b0) is 19.371368 (pomdp-solve).
ir::Model Tiger95();

/// The path of a model by name: a shared benchmark ("tiger.95.POMDP": ../shared/benchmarks/pomdp/)
/// or a model of models/ ("victim_search.ipomdp"); anything with a '/' is a path already.
std::string ModelPath(const std::string& name);

/// The model named as for ModelPath, loaded as `ipomdpc` loads it (validated, default options).
/// A failed load fails the calling test and returns an empty model.
ir::Model LoadModel(const std::string& name);

/// A test-case name for a model named as for ModelPath: its file name without the extension,
/// every character but letters and digits as '_' ("mini-hall2.POMDP" -> "mini_hall2"). For
/// INSTANTIATE_TEST_SUITE_P, so CTest's names of parameterized cases are stable.
std::string CaseName(const std::string& model);

/// The distance between two vector sets: max over each vector of the sup-norm distance to the
/// nearest vector of the other set, both ways (0 exactly when they hold the same vectors).
double SetDistance(const core::ValueFunction& x, const core::ValueFunction& y);

}  // namespace ipomdpc::support
