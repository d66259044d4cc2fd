#include "common/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "surfvol/errors.h"

namespace surfvol::detail {

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t)>& body,
                  const ProgressCallback& progress, double progress_begin, double progress_end) {
  if (n == 0) return;
  const int concurrency = threads > 0 ? threads : tbb::info::default_concurrency();
  // Without a callback one step covers everything; with one, about 20 steps
  // keep the callback lively without starving the threads.
  const std::size_t steps = progress ? 20 : 1;
  const std::size_t step = std::max<std::size_t>(1, (n + steps - 1) / steps);
  // Grain: about 8 tasks per thread and step, so that uneven items even out.
  // No fixed minimum: one of 256 items made each 205-tile step of a 512 x 512
  // render with a progress callback a single task, so such renders ran on one
  // thread (2026-12-24: 0.089 s instead of 0.047 s a frame).
  const std::size_t grain = std::max<std::size_t>(1, step / (std::size_t(concurrency) * 8));
  tbb::task_arena arena(concurrency);
  for (std::size_t begin = 0; begin < n; begin += step) {
    const std::size_t end = std::min(n, begin + step);
    if (concurrency == 1) {
      body(begin, end);
    } else {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, grain),
                          [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
      });
    }
    if (progress && !progress(progress_begin + (progress_end - progress_begin) * double(end) / double(n)))
      throw Cancelled();
  }
}

}  // namespace surfvol::detail
