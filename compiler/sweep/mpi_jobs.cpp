// The MPI transport of the sweep runner (built only with MPI: IPOMDPC_HAVE_MPI). Rank 0's main
// thread dispatches: it polls for requests (a sleeping poll, not a blocking receive, which in
// Open MPI spins a core that rank 0's own worker threads need), answers each with the next job
// index or -1 (no more), and records the result each request carries. MPI is called from the
// main thread only (MPI_THREAD_FUNNELED).
//
// Every call goes through the profiling names (PMPI_*), which every MPI library defines: Ipopt's
// sequential MUMPS (libmumps_seq) exports dummy MPI_Init, MPI_Comm_rank and MPI_Finalize, and
// when the loader meets it before libmpi every rank would be told it is rank 0.

#include <mpi.h>

#include <cstdint>
#include <cstdlib>
#include <thread>

#include "sweep/jobs.hpp"

namespace ipomdpc::sweep {

bool BuiltWithMpi() { return true; }

namespace detail {
namespace {

constexpr int kTagRequest = 1;  // worker -> 0: a result line (empty: the first request)
constexpr int kTagJob = 2;      // 0 -> worker: int64 job index, -1: stop

void EnsureInitialized() {
  int initialized = 0;
  PMPI_Initialized(&initialized);
  if (initialized) return;
  int provided = 0;
  PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit([] {
    int finalized = 0;
    PMPI_Finalized(&finalized);
    if (!finalized) PMPI_Finalize();
  });
}

void Worker(Shared& shared) {
  std::string result;
  for (;;) {
    PMPI_Send(result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kTagRequest, MPI_COMM_WORLD);
    int64_t index = -1;
    PMPI_Recv(&index, 1, MPI_INT64_T, 0, kTagJob, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0 || static_cast<size_t>(index) >= shared.keys.size()) return;
    const size_t i = static_cast<size_t>(index);
    const Outcome o = shared.RunOne(i);
    result = o.discard ? std::string() : OutcomeLine(i, shared.keys[i], o);
  }
}

void Dispatcher(Shared& shared, int ranks, int threads) {
  std::vector<std::thread> pool;
  const auto work = [&shared] {
    while (auto index = shared.Take()) shared.Record(*index, shared.RunOne(*index));
  };
  for (int t = 0; t < threads; ++t) pool.emplace_back(work);
  int active = ranks - 1;
  std::string buf;
  while (active > 0) {
    int flag = 0;
    MPI_Status status;
    PMPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    int count = 0;
    PMPI_Get_count(&status, MPI_CHAR, &count);
    buf.assign(static_cast<size_t>(count), '\0');
    PMPI_Recv(buf.data(), count, MPI_CHAR, status.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (!buf.empty()) {
      size_t index = 0;
      std::string key;
      Outcome o;
      if (ParseOutcomeLine(buf, &index, &key, &o) && index < shared.keys.size() && key == shared.keys[index])
        shared.Record(index, std::move(o));
    }
    const std::optional<size_t> next = shared.Take();
    const int64_t reply = next ? static_cast<int64_t>(*next) : -1;
    PMPI_Send(&reply, 1, MPI_INT64_T, status.MPI_SOURCE, kTagJob, MPI_COMM_WORLD);
    if (reply < 0) --active;
  }
  for (std::thread& t : pool) t.join();
}

}  // namespace

MpiWorld StartMpi() {
  EnsureInitialized();
  MpiWorld w;
  PMPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &w.ranks);
  return w;
}

void RunOverMpi(Shared& shared, const MpiWorld& world, int threads) {
  if (world.rank != 0)
    Worker(shared);
  else
    Dispatcher(shared, world.ranks, threads);
}

}  // namespace detail
}  // namespace ipomdpc::sweep
