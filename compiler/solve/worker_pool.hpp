#pragma once
// The solvers' names for core's worker pool (core/worker_pool.hpp), so solve/ code says
// WorkerPool and ResolveThreads as the rest of its vocabulary (solve/solver.hpp).

#include "core/worker_pool.hpp"

namespace ipomdpc::solve {
using core::ResolveThreads;
using core::WorkerPool;
}  // namespace ipomdpc::solve
