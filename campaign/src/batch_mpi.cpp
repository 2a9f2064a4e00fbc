// The MPI transport of the batch runner: the isim_mpi module (batch_comm.hpp; built only with
// ISIM_WITH_MPI), which alone links Open MPI. Waiting is done by
// polling with short sleeps, never in a blocking MPI call: Open MPI's blocking calls spin at
// 100 % CPU, which would take a core from the worker threads of the same rank.
#include <mpi.h>

#include <chrono>
#include <climits>
#include <cstring>
#include <list>
#include <stdexcept>
#include <thread>

#include "batch_comm.hpp"
#include "isim/base/module_loader.hpp"

namespace isim::campaign {

namespace {

constexpr int kRunTag = 1;
// Waiting for a run to finish (milliseconds to seconds) vs. for a message in transfer (microseconds).
constexpr auto kWaitPoll = std::chrono::milliseconds(1);
constexpr auto kTransferPoll = std::chrono::microseconds(20);

int CheckedCount(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("MPI message above 2 GiB");
  return static_cast<int>(n);
}

class MpiComm final : public BatchComm {
 public:
  MpiComm() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = MPI_THREAD_SINGLE;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns_ = true;
      if (provided < MPI_THREAD_FUNNELED) {
        MPI_Finalize();
        throw std::runtime_error("MPI: no MPI_THREAD_FUNNELED support (the batch runner's worker threads need it)");
      }
    }
    // A communicator of our own, so no other MPI user can match our messages.
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }

  ~MpiComm() override {
    MPI_Comm_free(&comm_);
    if (owns_) MPI_Finalize();
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void Broadcast(std::string* bytes) override {
    unsigned long long n = bytes->size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
    bytes->resize(n);
    MPI_Bcast(bytes->data(), CheckedCount(n), MPI_CHAR, 0, comm_);
  }

  std::vector<std::string> Gather(const std::string& bytes) override {
    const int n = CheckedCount(bytes.size());
    std::vector<int> counts(rank_ == 0 ? size_ : 0), displs(counts.size());
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displs[r] = CheckedCount(total);
      total += counts[r];
    }
    std::string all(CheckedCount(total), '\0');
    MPI_Gatherv(bytes.data(), n, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, 0, comm_);
    std::vector<std::string> out;
    for (std::size_t r = 0; r < counts.size(); ++r) out.push_back(all.substr(displs[r], counts[r]));
    return out;
  }

  void Post(std::string bytes) override {
    out_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    Outgoing& m = out_.back();  // list elements (and so the buffer) stay put until erased
    MPI_Isend(m.bytes.data(), CheckedCount(m.bytes.size()), MPI_CHAR, 0, kRunTag, comm_, &m.request);
  }

  void Progress() override {
    for (auto it = out_.begin(); it != out_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? out_.erase(it) : std::next(it);
    }
  }

  void Drain() override {
    for (Progress(); !out_.empty(); Progress()) std::this_thread::sleep_for(kWaitPoll);
  }

  std::string Receive(int from) override {
    MPI_Status st;
    int flag = 0;
    for (MPI_Iprobe(from, kRunTag, comm_, &flag, &st); !flag; MPI_Iprobe(from, kRunTag, comm_, &flag, &st))
      std::this_thread::sleep_for(kWaitPoll);
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string bytes(n, '\0');
    MPI_Request rq;
    // Messages from one rank with one tag match in the order sent: this is the probed one.
    MPI_Irecv(bytes.data(), n, MPI_CHAR, from, kRunTag, comm_, &rq);
    for (MPI_Test(&rq, &flag, MPI_STATUS_IGNORE); !flag; MPI_Test(&rq, &flag, MPI_STATUS_IGNORE))
      std::this_thread::sleep_for(kTransferPoll);
    return bytes;
  }

  [[noreturn]] void Abort(int code) override {
    MPI_Abort(comm_, code);
    std::_Exit(code);
  }

 private:
  struct Outgoing {
    std::string bytes;
    MPI_Request request;
  };
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
  std::list<Outgoing> out_;
};

class OpenMpiModule final : public MpiModule {
 public:
  std::unique_ptr<BatchComm> MakeComm() const override { return std::make_unique<MpiComm>(); }
};

}  // namespace
}  // namespace isim::campaign

extern "C" __attribute__((visibility("default"))) const void* isim_module_isim_mpi(const char* abi) {
  static const isim::campaign::OpenMpiModule module;
  return std::strcmp(abi, isim::kModuleAbi) == 0 ? &module : nullptr;
}
