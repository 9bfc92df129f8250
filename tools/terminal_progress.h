// Rendering of progress reports for the command line: on a terminal one self-overwriting line
// on stderr (at most ten updates a second), otherwise one plain log line per finished step.
#pragma once

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "voussoir/progress.h"

namespace voussoir::cli {

/// Progress on stderr; silent when `quiet`.
class TerminalProgress : public Progress {
 public:
  explicit TerminalProgress(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  ~TerminalProgress() override { end_line(); }

  void report(const ProgressEvent& e, bool final) override {
    if (quiet_) return;
    // "step/total " when known; a report without a count (step and total 0) shows none.
    const std::string count = e.total > 0 ? fmt::format("{}/{} ", e.step, e.total)
                                          : (e.step > 0 ? fmt::format("{} ", e.step) : "");
    if (!tty_) {
      if (final) fmt::print(stderr, "[{}] {}{}\n", e.stage, count, e.message);
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!final && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    fmt::print(stderr, "\r\033[K[{}] {}{}", e.stage, count, e.message);
    open_ = true;
    if (final) end_line();
    std::fflush(stderr);
  }

 private:
  void end_line() {
    if (open_) fmt::print(stderr, "\n");
    open_ = false;
  }
  bool quiet_, tty_, open_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace voussoir::cli
