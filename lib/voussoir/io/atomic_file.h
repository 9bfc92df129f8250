// Writing output files so that a failed run never leaves half a file.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace voussoir {

/// Writes `content` to a temporary file beside `path` and renames it over `path`.
/// Creates missing parent directories. Throws InputError (naming the path) on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// Replaces the directory `dir` in one step, so that a process killed at any moment leaves it
/// either as it was or complete. `write` fills a staging directory beside it (".NAME.staging"),
/// which starts as a copy of dir's current contents (so files `write` does not touch are
/// kept); the staging directory is then exchanged with dir atomically (Linux renameat2
/// RENAME_EXCHANGE, or a plain rename when dir does not exist yet) and the old contents are
/// removed. A staging directory left by a killed run is discarded first. When no staging
/// directory can be made beside dir, or dir holds the working directory, it is written in
/// place instead (file by file, each atomically). Throws InputError
/// naming dir when it cannot be prepared or replaced; what `write` throws leaves dir as it was.
void write_directory_atomically(const std::filesystem::path& dir,
                                const std::function<void(const std::filesystem::path&)>& write);

}  // namespace voussoir
