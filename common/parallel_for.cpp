#include "common/parallel_for.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace smoothsim {

int hardwareThreads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& task) {
  if (threads < 1) {
    throw std::invalid_argument("parallelFor: threads must be >= 1, got " + std::to_string(threads));
  }
  std::mutex mutex;
  std::size_t next = 0;           // the next index to hand out
  bool failed = false;            // a task threw: hand out no more
  std::size_t failed_index = n;   // the lowest index that threw
  std::exception_ptr failure;
  const auto work = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failed || next == n) return;
        i = next++;
      }
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        failed = true;
        if (i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
      }
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();  // the caller is the first worker
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace smoothsim
