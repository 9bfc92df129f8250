// Access to the paper authors' data (../shared/data/upstream) from tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace voussoir::testing {

/// The directory named by VOUSSOIR_DATA_DIR, if it is set and exists.
inline std::optional<std::filesystem::path> upstream_data_dir() {
  const char* dir = std::getenv("VOUSSOIR_DATA_DIR");
  if (dir == nullptr || *dir == '\0' || !std::filesystem::is_directory(dir)) return std::nullopt;
  return std::filesystem::path(dir);
}

/// The directory of the authors' code runs, `upstream-run/` beside the data directory
/// (VOUSSOIR_RUN_DIR overrides).
inline std::optional<std::filesystem::path> upstream_run_dir() {
  if (const char* dir = std::getenv("VOUSSOIR_RUN_DIR"); dir != nullptr && *dir != '\0')
    return std::filesystem::is_directory(dir) ? std::optional(std::filesystem::path(dir))
                                              : std::nullopt;
  auto data = upstream_data_dir();
  if (!data) return std::nullopt;
  auto run = data->parent_path() / "upstream-run";
  if (!std::filesystem::is_directory(run)) return std::nullopt;
  return run;
}

/// Path of the project's own datasets/ folder.
inline std::filesystem::path project_datasets_dir() { return VOUSSOIR_SOURCE_DIR "/datasets"; }

}  // namespace voussoir::testing

/// Skips the current test with a clear message when the upstream data is absent.
#define VOUSSOIR_REQUIRE_UPSTREAM_DATA(var)                                                 \
  auto var##_opt = ::voussoir::testing::upstream_data_dir();                                \
  if (!var##_opt)                                                                           \
    GTEST_SKIP() << "upstream data not found: set VOUSSOIR_DATA_DIR to ../shared/data/upstream"; \
  const std::filesystem::path var = *var##_opt
