// Writing output files so that a failed run never leaves half a file.
#pragma once

#include <filesystem>
#include <string_view>

namespace voussoir {

/// Writes `content` to a temporary file beside `path` and renames it over `path`.
/// Creates missing parent directories. Throws InputError (naming the path) on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace voussoir
