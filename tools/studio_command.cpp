// `voussoir studio`: design a shell interactively in the browser (tools/studio/).
#include <memory>

#include "commands.h"
#include "studio/studio_server.h"

namespace voussoir::cli {

Runner add_studio_command(CLI::App& app) {
  auto args = std::make_shared<studio::StudioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "studio",
      "a local web server and page to design a shell interactively: place the tiling on the "
      "surface with live feedback (coverage, dropped polygons, ARAP distortion), run the "
      "pipeline with its progress streamed, cancel, and compare the runs' reports "
      "(docs/studio.md)");
  cmd->add_option("--port", args->port, "the port to listen on (0: any free one; default 8765)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", args->host,
                  "the address to bind (default 127.0.0.1: this machine only)");
  cmd->add_option("--workdir", args->workdir,
                  "where uploads and runs are written (default ./voussoir-studio)");
  cmd->add_option("--jobs", args->jobs, "runs at a time; the others queue (default 1)")
      ->check(CLI::Range(1, 64));
  auto threads = std::make_shared<int>(0);
  add_threads_option(*cmd, *threads);
  auto megabytes = std::make_shared<double>(64);
  cmd->add_option("--max-upload-mb", *megabytes,
                  "the largest request body, e.g. an uploaded mesh (MB, default 64)")
      ->check(CLI::Range(0.001, 4096.0));
  return [args, megabytes, threads]() -> int {
    const auto limit = limit_threads(*threads);
    args->max_upload_bytes = static_cast<std::size_t>(*megabytes * (1 << 20));
    return studio::serve_studio(*args);
  };
}

}  // namespace voussoir::cli
