// Reading a JSON file with the InputError messages of the other readers (internal).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace voussoir::detail {

/// The JSON text of `path`, parsed. Throws InputError naming the file for a missing file
/// ("file not found", then `missing_hint` in parentheses when given), a directory or an
/// unreadable file, and naming the file and line for a syntax error.
nlohmann::json read_json_file(const std::filesystem::path& path,
                              const std::string& missing_hint = "");

/// `text` parsed as JSON; throws InputError naming `name` and the line for a syntax error, and
/// for a number too large for a double.
nlohmann::json parse_json_text(std::string_view text, const std::string& name);

}  // namespace voussoir::detail
