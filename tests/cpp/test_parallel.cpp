// detail::parallel_for (native/src/common/parallel.h): every item once, the
// progress callback in order, and each step of a run with progress shared by
// the threads.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "common/parallel.h"

using namespace surfvol;

TEST(ParallelFor, EachStepOfARunWithProgressIsSharedByTheThreads) {
  // 4096 items in 20 steps of about 205, as the tiles of a 512 x 512 render
  // with a progress callback: a fixed minimum grain of 256 items once made
  // every such step a single task, run by one thread.
  constexpr std::size_t n = 4096;
  std::vector<int> seen(n, 0);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::size_t chunks = 0;
  int steps = 0;
  double last = 0;
  detail::parallel_for(
      n, 2,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++seen[i];
        std::this_thread::sleep_for(std::chrono::microseconds(200));  // work enough for the other thread to take some
        const std::lock_guard<std::mutex> lock(mutex);
        threads.insert(std::this_thread::get_id());
        ++chunks;
      },
      [&](double fraction) {
        EXPECT_GT(fraction, last);
        last = fraction;
        ++steps;
        return true;
      });
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << i;
  EXPECT_EQ(steps, 20);
  EXPECT_EQ(last, 1.0);
  EXPECT_GE(chunks, std::size_t(2 * steps));  // every step split
  // Two threads take part where the machine has two cores (CI's has).
  if (std::thread::hardware_concurrency() >= 2) EXPECT_EQ(threads.size(), 2u);
}
