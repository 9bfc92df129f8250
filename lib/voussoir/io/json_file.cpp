#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>

#include "voussoir/io/detail/json_file.h"
#include "voussoir/io/input_error.h"

namespace voussoir::detail {

namespace {

namespace fs = std::filesystem;

/// The InputError of a syntax error: the line of the offending character and the parser's
/// words without its "[json.exception...] parse error at line L, column C: " prefix.
InputError syntax_error(const std::string& name, const std::string& text,
                        const nlohmann::json::parse_error& e) {
  // e.byte is the 1-based position of the offending character.
  const std::size_t end = std::min(text.size(), e.byte > 0 ? e.byte - 1 : 0);
  const auto newlines = std::count(text.begin(), text.begin() + static_cast<long>(end), '\n');
  std::string what = e.what();
  if (const auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
  return InputError(name, 1 + static_cast<int>(newlines), "not valid JSON (" + what + ")");
}

}  // namespace

nlohmann::json read_json_file(const fs::path& path, const std::string& missing_hint) {
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    throw InputError(
        name, 0,
        missing_hint.empty() ? "file not found" : fmt::format("file not found ({})", missing_hint));
  if (status.type() == fs::file_type::directory) throw InputError(name, 0, "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) throw InputError(name, 0, "cannot read file");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(name, 0, "cannot read file");
  return parse_json_text(text, name);
}

nlohmann::json parse_json_text(std::string_view text, const std::string& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw syntax_error(name, std::string(text), e);
  } catch (const nlohmann::json::exception& e) {  // out_of_range for a number like 1e999
    throw InputError(name, 0, fmt::format("not valid JSON: {}", e.what()));
  }
}

}  // namespace voussoir::detail
