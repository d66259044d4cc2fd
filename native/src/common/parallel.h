// Internal: parallel loops with a thread count, progress and cancellation.
#pragma once
#include <cstddef>
#include <functional>

#include "surfvol/progress.h"

namespace surfvol::detail {

// Runs body(begin, end) over [0, n) in parallel on `threads` threads (0: all
// cores). With a progress callback the range is cut into steps; the callback
// runs on the calling thread between steps, with the fraction
// progress_begin + (progress_end - progress_begin) * done / n, and a false
// return throws Cancelled.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t)>& body,
                  const ProgressCallback& progress = {}, double progress_begin = 0.0, double progress_end = 1.0);

}  // namespace surfvol::detail
