// parallelFor (common/parallel_for.hpp): every index once, tasks really overlap on two threads,
// and a failure raises what a serial run raises.

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/parallel_for.hpp"

using smoothsim::parallelFor;

TEST_CASE("parallelFor: every index runs exactly once, for any thread count", "[parallel]") {
  for (const int threads : {1, 2, 3, 8}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{37}}) {
      std::vector<std::atomic<int>> calls(n);
      parallelFor(n, threads, [&](std::size_t i) { calls[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) {
        INFO("threads " << threads << ", n " << n << ", index " << i);
        CHECK(calls[i].load() == 1);
      }
    }
  }
  CHECK(smoothsim::hardwareThreads() >= 1);
}

TEST_CASE("parallelFor: two threads run two tasks at the same time", "[parallel]") {
  // Each task waits for the other to have started: only possible if both run concurrently (a
  // serial run would time out, and the test reports it instead of hanging).
  std::mutex m;
  std::condition_variable cv;
  int started = 0;
  std::vector<bool> met(2, false);
  parallelFor(2, 2, [&](std::size_t i) {
    std::unique_lock<std::mutex> lock(m);
    ++started;
    cv.notify_all();
    met[i] = cv.wait_for(lock, std::chrono::seconds(20), [&] { return started == 2; });
  });
  CHECK(met[0]);
  CHECK(met[1]);
}

TEST_CASE("parallelFor: the lowest failing index is rethrown, no index starts after a failure",
          "[parallel]") {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    INFO("threads " << threads);
    try {
      parallelFor(100, threads, [&](std::size_t i) {
        ran.fetch_add(1);
        if (i == 3 || i == 5) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "task 3");
    }
    // Indices 0..3 always ran (handed out in order); on one thread nothing after the failure.
    CHECK(ran.load() >= 4);
    if (threads == 1) CHECK(ran.load() == 4);
  }
  CHECK_THROWS_AS(parallelFor(1, 0, [](std::size_t) {}), std::invalid_argument);
}
