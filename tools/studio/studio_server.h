// `voussoir studio`: a local web server and a single page to place a tiling on a surface with
// live feedback, run the pipeline as queued, cancellable jobs with their progress streamed, and
// look at and compare the results (docs/studio.md).
#pragma once

#include <filesystem>
#include <string>

namespace voussoir::studio {

/// Where and how the studio serves.
struct StudioOptions {
  std::string host = "127.0.0.1";  ///< the address it binds (loopback unless told otherwise)
  int port = 8765;                 ///< 0: any free port (printed)
  std::filesystem::path workdir = "voussoir-studio";  ///< uploads and runs; nothing outside
  int jobs = 1;                                       ///< runs at a time; the others queue
  std::size_t max_upload_bytes = 64u << 20;  ///< the largest request body (an uploaded mesh)
};

/// Serves until the process is stopped (SIGINT/SIGTERM end it cleanly). Prints the address on
/// stdout once it listens. Throws InputError when the address cannot be bound or the workdir
/// cannot be made.
int serve_studio(const StudioOptions& options);

}  // namespace voussoir::studio
