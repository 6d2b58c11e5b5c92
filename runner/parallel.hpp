#pragma once
// The runner's one worker pool: eval's runs and stress's jobs.
#include <cstddef>
#include <functional>

namespace pdtrack::cli {

// Calls job(k) once for every k in [0, count), spread over up to `threads`
// threads (the caller's among them), in no fixed order: a job writes only
// its own results, so that the outcome does not depend on the thread count.
void parallel_for(size_t count, int threads, const std::function<void(size_t)>& job);

}  // namespace pdtrack::cli
