// The one small interface through which long-running stages report progress. The CLI renders
// it (a self-overwriting line on a terminal, plain log lines otherwise); tests pass nothing.
#pragma once

#include <string>

namespace voussoir {

/// One progress report from a stage.
struct ProgressEvent {
  std::string stage;    ///< e.g. "optimize-mesh E1"
  int step = 0;         ///< iteration or item done so far
  int total = 0;        ///< expected number of steps, 0 if unknown
  std::string message;  ///< short human-readable state, e.g. "energy 1.2e-3"
};

/// Receives progress reports. Implementations must be cheap; stages call report() at most a
/// few times per iteration, from the thread that runs the stage.
class Progress {
 public:
  virtual ~Progress() = default;
  /// One report; `final` marks the last report of a stage (a renderer ends its line there).
  virtual void report(const ProgressEvent& event, bool final = false) = 0;
};

}  // namespace voussoir
