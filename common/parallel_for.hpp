#pragma once
// Independent tasks on a few threads, with the result of a serial run: parallelFor calls
// task(i) once for every i in [0, n) on up to `threads` threads (the caller's among them). The
// tasks must share nothing they write (each writes its own slot of a result the caller sized);
// then the outcome does not depend on the thread count or on which thread ran which index.
// Indices are handed out in increasing order as threads become free (dynamic scheduling: tasks
// of unequal length balance themselves).

#include <cstddef>
#include <functional>

namespace smoothsim {

/// The default worker count: the machine's hardware threads (std::thread::hardware_concurrency),
/// at least 1.
int hardwareThreads();

/// Runs task(0) … task(n − 1), each once, on min(threads, n) threads (threads >= 1, else
/// std::invalid_argument). If a task throws, no further index is started; once the running tasks
/// have returned, the exception of the lowest index that threw is rethrown — the one a serial
/// run (threads = 1) raises, since every lower index was started before it.
void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& task);

}  // namespace smoothsim
