#include "support/data_dirs.h"

#include <cstdlib>

namespace voussoir::support {

namespace {

std::optional<std::filesystem::path> env_path(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::filesystem::path(v);
}

}  // namespace

std::optional<std::filesystem::path> data_dir_from_environment() {
  if (auto p = env_path("VOUSSOIR_DATA_DIR")) return p;
  const auto fetched = std::filesystem::path(VOUSSOIR_SOURCE_DIR) / "data" / "upstream";
  std::error_code ec;
  if (std::filesystem::is_directory(fetched, ec)) return fetched;
  return std::nullopt;
}

std::filesystem::path default_data_dir() {
  return std::filesystem::path(VOUSSOIR_SOURCE_DIR) / ".." / "shared" / "data" / "upstream";
}

std::optional<std::filesystem::path> upstream_run_dir(
    const std::optional<std::filesystem::path>& data_dir) {
  if (auto p = env_path("VOUSSOIR_UPSTREAM_RUN_DIR")) return p;
  if (!data_dir) return std::nullopt;
  return *data_dir / ".." / "upstream-run";
}

}  // namespace voussoir::support
