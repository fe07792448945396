#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarmbuild {

/// A fixed set of worker threads for parallel loops. run() hands out the indices 0..count-1
/// to the workers and the calling thread, one at a time, and returns when all are done. The
/// task receives (worker, index) with worker in [0, threads()): a worker's own scratch space
/// can be indexed by it. Which worker runs which index varies, so a task must write its result
/// to a slot of its own index for results to be deterministic. run() is not reentrant and
/// must be called from one thread at a time.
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
  void drain(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* task_ = nullptr;
  int count_ = 0;
  int next_ = 0;
  int busy_ = 0;
  unsigned generation_ = 0;
  bool stop_ = false;
};

}  // namespace swarmbuild
