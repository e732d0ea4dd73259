// The sweep runner in a build without MPI: local threads only.

#include "sweep/jobs.hpp"

namespace ipomdpc::sweep {

bool BuiltWithMpi() { return false; }

namespace detail {
bool RunOverMpi(Shared&, int) { return false; }
}  // namespace detail

}  // namespace ipomdpc::sweep
