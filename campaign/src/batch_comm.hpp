// How the processes of one campaign talk (private to campaign/). The base class is one process
// alone (no messages); batch_mpi.cpp implements it on MPI when built with ISIM_WITH_MPI. Only
// the main thread calls it (MPI_THREAD_FUNNELED); worker threads never do.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "isim/base/errors.hpp"

namespace isim::campaign {

class BatchComm {
 public:
  virtual ~BatchComm() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  // Collective: every rank's `bytes` become rank 0's.
  virtual void Broadcast(std::string* bytes) { (void)bytes; }
  // Collective: rank 0 gets every rank's `bytes`, in rank order; the other ranks get nothing.
  virtual std::vector<std::string> Gather(const std::string& bytes) { return {bytes}; }
  // Ranks other than 0: queues `bytes` for rank 0 and returns at once; rank 0 receives them in
  // the order they were queued.
  virtual void Post(std::string bytes) {
    (void)bytes;
    ISIM_CHECK(false, "BatchComm::Post on a single process");
  }
  // Ranks other than 0: moves queued messages along (call it while waiting for other work).
  virtual void Progress() {}
  // Ranks other than 0: returns once every queued message has been received by rank 0.
  virtual void Drain() {}
  // Rank 0: the next message queued by rank `from`, waiting for it.
  virtual std::string Receive(int from) {
    (void)from;
    ISIM_CHECK(false, "BatchComm::Receive on a single process");
    return {};
  }
  // Ends every process of the campaign with `code` (a failure after the runs were split, when
  // an exception cannot reach the other ranks).
  [[noreturn]] virtual void Abort(int code) { std::_Exit(code); }
};

// The MPI transport (batch_mpi.cpp) is the isim_mpi module (libisim_mpi.so,
// isim/base/module_loader.hpp), loaded only when an MPI launcher started the process: only then
// does a process load Open MPI. MakeComm() is MPI_COMM_WORLD: it initialises MPI
// (MPI_THREAD_FUNNELED) unless it already is, and the communicator finalises it on destruction
// when it did. Throws std::runtime_error without FUNNELED support.
class MpiModule {
 public:
  virtual std::unique_ptr<BatchComm> MakeComm() const = 0;

 protected:
  ~MpiModule() = default;
};

}  // namespace isim::campaign
