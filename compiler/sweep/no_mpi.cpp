// The sweep runner in a build without MPI: local threads only.

#include "sweep/jobs.hpp"

namespace ipomdpc::sweep {

bool BuiltWithMpi() { return false; }

namespace detail {
MpiWorld StartMpi() { return {}; }
void RunOverMpi(Shared& shared, const MpiWorld&, int threads) { RunLocally(shared, threads); }
}  // namespace detail

}  // namespace ipomdpc::sweep
