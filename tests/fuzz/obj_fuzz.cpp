// libFuzzer target: the OBJ reader (parse_obj) and its write -> read round trip. See
// fuzz_targets.h.
#include <tbb/global_control.h>

#include <cstddef>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  // One input at a time: TBB's threads would only cost.
  static tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  return voussoir::fuzz::run(voussoir::fuzz::obj, data, size);
}
