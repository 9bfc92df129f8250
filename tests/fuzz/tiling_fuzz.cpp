// libFuzzer target: the tiling reader (parse_tiling, what read_tiling does with a file).
// See fuzz_targets.h.
#include <tbb/global_control.h>

#include <cstddef>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  // One input at a time: TBB's threads would only cost.
  static tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  return voussoir::fuzz::run(voussoir::fuzz::tiling, data, size);
}
