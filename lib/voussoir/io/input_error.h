// The exception type for problems in user input (files and arguments).
#pragma once

#include <stdexcept>
#include <string>

namespace voussoir {

/// A problem with an input file or argument. what() reads "FILE:LINE: PROBLEM" (or
/// "FILE: PROBLEM" when no line applies). The command-line tool prints it on one line and
/// exits with status 2.
class InputError : public std::runtime_error {
 public:
  /// The problem at line `line` (0: none) of `file`.
  InputError(std::string file, int line, std::string problem);

  /// The file or argument.
  const std::string& file() const { return file_; }
  /// 1-based line number, or 0 when the problem is not tied to one line.
  int line() const { return line_; }
  /// The problem, without the place.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string problem_;
};

}  // namespace voussoir
