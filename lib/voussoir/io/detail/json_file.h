// Reading a JSON file with the InputError messages of the other readers (internal).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace voussoir::detail {

/// The JSON text of `path`, parsed. Throws InputError naming the file for a missing file
/// ("file not found", then `missing_hint` in parentheses when given), a directory or an
/// unreadable file, and naming the file and line for a syntax error.
nlohmann::json read_json_file(const std::filesystem::path& path,
                              const std::string& missing_hint = "");

}  // namespace voussoir::detail
