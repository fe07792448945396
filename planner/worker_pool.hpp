#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmbuild {

/// The CPUs this process may run on: the smaller of its affinity mask's count
/// (sched_getaffinity) and SLURM_CPUS_PER_TASK where Slurm sets it; at least 1. What a
/// thread count of 0 ("automatic") means, so that a job given 2 CPUs of a 64-core node takes 2.
int allowedCpus();

/// A fixed set of worker threads for parallel loops. run() hands out the indices 0..count-1
/// to the workers and the calling thread, one at a time, and returns when all are done. The
/// task receives (worker, index) with worker in [0, threads()): a worker's own scratch space
/// can be indexed by it. Which worker runs which index varies, so a task must write its result
/// to a slot of its own index for results to be deterministic. run() is not reentrant and
/// must be called from one thread at a time.
///
/// Made for many short runs in a row (a planning stage every few hundred microseconds): indices
/// are claimed with one atomic operation, and an idle worker spins for about a tenth of a
/// millisecond before it sleeps, so that the next run does not wait for it to be woken.
class WorkerPool {
 public:
  /// `threads` >= 1 counts the caller: threads - 1 workers are started.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  void run(int count, const std::function<void(int worker, int index)>& task);

 private:
  void work(int worker);
  void drain(int worker, uint32_t generation);

  std::vector<std::thread> workers_;
  // The run being handed out: its generation (high 32 bits) and next index (low 32 bits). A
  // worker claims an index only while the generation is the one it was woken for.
  std::atomic<uint64_t> ticket_{0};
  std::atomic<uint32_t> generation_{0};
  std::atomic<int> count_{0};
  std::atomic<int> done_{0};  // indices finished in this run
  std::atomic<const std::function<void(int, int)>*> task_{nullptr};
  std::atomic<bool> stop_{false};
  // Sleeping workers wait here.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<int> sleepers_{0};
};

}  // namespace swarmbuild
