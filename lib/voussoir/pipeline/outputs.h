// Writing a run or a build directory as the voussoir program and the Python module write it:
// every file replaced in one step (write_directory_atomically), the glTF of M' and the report
// included.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>

#include "voussoir/build/build.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/pipeline/run.h"

namespace voussoir {

/// What a directory holds besides the results.
struct OutputExtras {
  /// Also write M' as binary glTF here ("" for none). Inside the directory it is replaced with
  /// the rest; elsewhere it is written once the directory is complete.
  std::filesystem::path gltf;
  bool report = true;  ///< write report.html (when the build has three.js)
};

/// The glTF file written, and what it holds.
struct GltfWritten {
  std::filesystem::path path;  ///< where it was written (as asked, not its staging place)
  std::size_t elements = 0;    ///< elements of M'
  std::size_t templates = 0;   ///< templates
};

/// What was written besides the results.
struct OutputsWritten {
  bool report = false;              ///< report.html was written
  std::optional<GltfWritten> gltf;  ///< the glTF file, when one was asked for
};

/// Writes run.json and the rest of write_run_outputs into `dir`, with the extras.
OutputsWritten write_run_directory(const RunOptions& options, const RunResult& result,
                                   const std::filesystem::path& dir,
                                   const OutputExtras& extras = {});

/// Writes build.json and the rest of write_build_outputs into `dir` (merge.json when `merged`,
/// none otherwise), with the extras.
OutputsWritten write_build_directory(const BuildResult& build, const MergeResult* merged,
                                     const MergeOptions& merge_options,
                                     const std::filesystem::path& dir,
                                     const OutputExtras& extras = {});

/// Writes M' of the shell directory `dir` as binary glTF to `gltf`.
GltfWritten write_directory_gltf(const std::filesystem::path& dir,
                                 const std::filesystem::path& gltf);

}  // namespace voussoir
