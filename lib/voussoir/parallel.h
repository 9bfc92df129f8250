// The library's one parallel loop over indices that may throw. Top-level: any stage may
// include it.
#pragma once

#include <tbb/parallel_for.h>

#include <cstddef>
#include <exception>
#include <vector>

namespace voussoir {

/// Runs body(i) for every i in [0, n) in parallel (TBB). Every call runs; then, if some threw,
/// the exception of the lowest such i is rethrown, so that which error is reported does not
/// depend on the threads.
template <class Body>
void parallel_for_each_index(std::size_t n, const Body& body) {
  std::vector<std::exception_ptr> errors(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    try {
      body(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace voussoir
