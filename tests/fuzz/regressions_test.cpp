// The fuzz targets (fuzz_targets.h) replayed in the default suite, built like every test:
// each seed input (corpus/TARGET/) and each input a fuzzer once crashed on (regressions/
// TARGET/) must run without a crash and throw nothing but the documented input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(VOUSSOIR_SOURCE_DIR) / "tests" / "fuzz";

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs the target on every file of corpus/TARGET and regressions/TARGET; returns how many.
int replay(const std::string& target, const std::function<bool(std::string_view)>& run) {
  int count = 0;
  for (const char* dir : {"corpus", "regressions"}) {
    const fs::path folder = kFuzzDir / dir / target;
    if (!fs::is_directory(folder)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      SCOPED_TRACE(file.string());
      try {
        run(contents(file));
      } catch (const InputError&) {
      } catch (const std::invalid_argument&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << "unexpected exception: " << e.what();
      }
      ++count;
    }
  }
  return count;
}

TEST(FuzzReplay, Obj) { EXPECT_GT(replay("obj", fuzz::obj), 0); }
TEST(FuzzReplay, Tiling) { EXPECT_GT(replay("tiling", fuzz::tiling), 0); }
TEST(FuzzReplay, BlocksJson) { EXPECT_GT(replay("blocks_json", fuzz::blocks_json), 0); }
TEST(FuzzReplay, Structure) { EXPECT_GT(replay("structure", fuzz::structure), 0); }

}  // namespace
}  // namespace voussoir
