// Where tests and benchmarks find the paper authors' data, under one set of names.
#pragma once

#include <filesystem>
#include <optional>

namespace voussoir::support {

/// The authors' data: $VOUSSOIR_DATA_DIR when set and not empty (../shared/data/upstream in
/// this workplace), else data/upstream in the source tree when it exists (where
/// scripts/get-data puts it).
std::optional<std::filesystem::path> data_dir_from_environment();

/// ../shared/data/upstream beside the source tree: where the data is in this workplace (the
/// benchmarks' fallback when data_dir_from_environment() has none).
std::filesystem::path default_data_dir();

/// What to do when the authors' data is absent, for skip and error messages.
inline constexpr const char* kDataAbsentHint =
    "the authors' data is absent: run scripts/get-data or set VOUSSOIR_DATA_DIR";

/// The authors' code run on our machines: $VOUSSOIR_UPSTREAM_RUN_DIR, else upstream-run/
/// beside `data_dir` (none without one).
std::optional<std::filesystem::path> upstream_run_dir(
    const std::optional<std::filesystem::path>& data_dir);

}  // namespace voussoir::support
