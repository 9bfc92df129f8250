#include "voussoir/io/input_error.h"

#include <utility>

namespace voussoir {

namespace {

/// The what() text: "FILE:LINE: PROBLEM", or "FILE: PROBLEM" when line is 0.
std::string describe(const std::string& file, int line, const std::string& problem) {
  std::string text = file;
  if (line != 0) {
    text += ':';
    text += std::to_string(line);
  }
  text += ": ";
  text += problem;
  return text;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string problem)
    : std::runtime_error(describe(file, line, problem)),
      file_(std::move(file)),
      line_(line),
      problem_(std::move(problem)) {}

}  // namespace voussoir
