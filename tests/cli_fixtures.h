// Running the `voussoir` program from tests (VOUSSOIR_CLI is its path).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fixtures.h"

namespace voussoir::testing {

/// Writes `text` to `path` (binary, replacing it).
inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// `s` quoted for /bin/sh.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
inline std::string quote(const std::filesystem::path& p) { return quote(p.string()); }

/// Exit status and output of one run of the program.
struct RunResult {
  int status = -1;
  std::string out, err;
};

/// Runs the program with the given (already quoted) arguments; captures stdout and stderr
/// into files of `dir`.
inline RunResult run_cli(const TempDir& dir, const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      quote(std::string(VOUSSOIR_CLI)) + " " + args + " >" + quote(out) + " 2>" + quote(err);
  const int raw = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// Number of newline characters.
inline int line_count(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Status 2 and exactly one line on stderr, starting "voussoir: error: " and holding
/// `fragment`.
inline void expect_bad_input(const RunResult& r, const std::string& fragment) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("voussoir: error: ", 0), 0u) << "stderr: " << r.err;
  EXPECT_EQ(line_count(r.err), 1) << "stderr: " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos)
      << "stderr '" << r.err << "' lacks '" << fragment << "'";
}

/// The last line of a program's output (trailing newlines ignored).
inline std::string last_line(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace voussoir::testing
