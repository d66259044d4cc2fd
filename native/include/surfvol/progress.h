// Progress reporting and cancellation shared by all long-running functions.
#pragma once
#include <functional>

namespace surfvol {

// Called with the finished fraction in [0, 1], always on the calling thread.
// Return false to cancel: the function then throws surfvol::Cancelled and
// leaves its outputs untouched.
using ProgressCallback = std::function<bool(double fraction)>;

}  // namespace surfvol
