#pragma once
// smoothsim::common — an allocation that failed, with its size. The replaced operator new of the
// CLI (experiments/cli/allocation.cpp) records the size of a failed `new`; Eigen allocates with
// std::malloc and throws a plain std::bad_alloc, so code that allocates a large Eigen array
// catches that and rethrows AllocationFailure, which the CLI reports as one line with the size.

#include <cstddef>
#include <new>

namespace smoothsim::common {

class AllocationFailure : public std::bad_alloc {
 public:
  explicit AllocationFailure(std::size_t bytes) : bytes_(bytes) {}
  [[nodiscard]] std::size_t bytes() const { return bytes_; }  ///< the size requested [bytes]
  [[nodiscard]] const char* what() const noexcept override { return "allocation failed"; }

 private:
  std::size_t bytes_;
};

}  // namespace smoothsim::common
