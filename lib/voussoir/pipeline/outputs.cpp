#include "voussoir/pipeline/outputs.h"

#include <functional>
#include <system_error>

#include "voussoir/export/gltf.h"
#include "voussoir/export/report.h"
#include "voussoir/export/shell_files.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/merge/merge_report.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;

/// Where `file` goes in the staging directory `stage` of `out` when it lies inside `out`, so
/// that it is replaced with the rest; empty when it lies elsewhere.
fs::path staged(const fs::path& file, const fs::path& out, const fs::path& stage) {
  if (file.empty()) return {};
  const fs::path rel = fs::absolute(file).lexically_normal().lexically_relative(
      fs::absolute(out).lexically_normal());
  if (rel.empty() || *rel.begin() == "..") return {};
  return stage / rel;
}

/// Replaces `dir` in one step: `write_results` fills the staging directory, then the glTF
/// (when inside `dir`) and the report; a glTF elsewhere follows once `dir` is complete.
OutputsWritten write_directory(const fs::path& dir, const OutputExtras& extras,
                               const std::function<void(const fs::path&)>& write_results) {
  OutputsWritten written;
  write_directory_atomically(dir, [&](const fs::path& stage) {
    write_results(stage);
    if (const fs::path to = staged(extras.gltf, dir, stage); !to.empty()) {
      written.gltf = write_directory_gltf(stage, to);
      written.gltf->path = extras.gltf;
    }
    if (extras.report && report_available()) {
      write_report(stage);
      written.report = true;
    }
  });
  if (!extras.gltf.empty() && !written.gltf) written.gltf = write_directory_gltf(dir, extras.gltf);
  return written;
}

}  // namespace

GltfWritten write_directory_gltf(const fs::path& dir, const fs::path& gltf) {
  const ShellFiles shell = read_shell_files(dir);
  write_gltf(shell, gltf);
  return {gltf, shell.elements.size(), shell.templates.size()};
}

OutputsWritten write_run_directory(const RunOptions& options, const RunResult& result,
                                   const fs::path& dir, const OutputExtras& extras) {
  return write_directory(dir, extras,
                         [&](const fs::path& stage) { write_run_outputs(options, result, stage); });
}

OutputsWritten write_build_directory(const BuildResult& build, const MergeResult* merged,
                                     const MergeOptions& merge_options, const fs::path& dir,
                                     const OutputExtras& extras) {
  return write_directory(dir, extras, [&](const fs::path& stage) {
    write_build_outputs(build, stage);
    if (merged) {
      write_merge_report(stage, *merged, merge_options, build.metrics);
    } else {
      std::error_code ec;  // a merge report of an earlier merge here no longer applies
      fs::remove(stage / "merge.json", ec);
    }
  });
}

}  // namespace voussoir
