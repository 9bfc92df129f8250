// Access to the paper authors' data ($VOUSSOIR_DATA_DIR, else data/upstream from
// scripts/get-data) from tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "support/data_dirs.h"

namespace voussoir::testing {

/// The directory named by VOUSSOIR_DATA_DIR, else data/upstream in the source tree
/// (scripts/get-data), if it exists (tests do not look elsewhere: without it, the tests on the
/// authors' data skip).
inline std::optional<std::filesystem::path> upstream_data_dir() {
  const auto dir = support::data_dir_from_environment();
  if (!dir || !std::filesystem::is_directory(*dir)) return std::nullopt;
  return dir;
}

/// The directory of the authors' code runs (support::upstream_run_dir():
/// $VOUSSOIR_UPSTREAM_RUN_DIR, else upstream-run/ beside the data directory), if it exists.
inline std::optional<std::filesystem::path> upstream_run_dir() {
  const auto run = support::upstream_run_dir(upstream_data_dir());
  if (!run || !std::filesystem::is_directory(*run)) return std::nullopt;
  return run;
}

/// Path of the project's own datasets/ folder.
inline std::filesystem::path project_datasets_dir() { return VOUSSOIR_SOURCE_DIR "/datasets"; }

}  // namespace voussoir::testing

/// Skips the current test with a clear message when the upstream data is absent.
#define VOUSSOIR_REQUIRE_UPSTREAM_DATA(var)                             \
  auto var##_opt = ::voussoir::testing::upstream_data_dir();            \
  if (!var##_opt) GTEST_SKIP() << ::voussoir::support::kDataAbsentHint; \
  const std::filesystem::path var = *var##_opt
