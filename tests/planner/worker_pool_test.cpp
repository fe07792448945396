#include "planner/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace swarmbuild {
namespace {

TEST(WorkerPoolTest, RunsEveryIndexExactlyOnceOnItsWorkers) {
  for (int threads : {1, 2, 4}) {
    WorkerPool dut(threads);
    EXPECT_EQ(dut.threads(), threads);
    for (int round = 0; round < 50; ++round) {
      const int count = round % 7 * 13;
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      std::atomic<bool> badWorker{false};
      dut.run(count, [&](int worker, int index) {
        if (worker < 0 || worker >= threads) badWorker = true;
        ++hits[static_cast<std::size_t>(index)];
      });
      EXPECT_FALSE(badWorker);
      for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
    }
  }
}

}  // namespace
}  // namespace swarmbuild
