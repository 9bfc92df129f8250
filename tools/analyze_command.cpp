// `voussoir analyze`: rigid-block equilibrium of a structure under self-weight, its margin
// against horizontal load and an assembly sequence with falsework.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <memory>

#include "commands.h"
#include "structure_input.h"
#include "voussoir/analysis/analyze.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/input_error.h"

namespace voussoir::cli {

namespace {

struct AnalyzeArgs {
  StructureInput input;
  AnalysisOptions analysis;
  std::vector<std::string> supports;
  std::filesystem::path json;
  bool no_sequence = false;
  bool check = false;
  bool quiet = false;
  int threads = 0;
};

}  // namespace

SupportChoice parse_support_choice(const std::vector<std::string>& words, bool have_base_mesh) {
  SupportChoice c;
  if (words.empty()) {
    if (have_base_mesh) return c;
    throw InputError("--supports", 0,
                     "without --base-mesh say which elements are supports: 'z-below H' (a vertex "
                     "at or below height H) or a file of element numbers");
  }
  if (words[0] == "boundary" && words.size() == 1) return c;
  if (words[0] == "z-below") {
    const auto h = words.size() == 2 ? whole_text_number(words[1]) : std::nullopt;
    if (!h || !std::isfinite(*h))
      throw InputError("--supports", 0,
                       "'z-below' needs one finite height, as in --supports z-below 0.05");
    c.rule = SupportRule::kBelow;
    c.height = *h;
    return c;
  }
  if (words.size() != 1)
    throw InputError(
        "--supports", 0,
        fmt::format("expected 'boundary', 'z-below H' or a file, got '{}'", fmt::join(words, " ")));
  return read_support_list(words[0]);
}

Runner add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Will it stand, and can it be built: rigid-block equilibrium under self-weight.\n"
      "At each vertex of each interface (the area facing faces share) a compressive force\n"
      "inside a linearized Coulomb cone; supports are fixed. Reports whether an equilibrium\n"
      "exists (CLP), the largest horizontal load factor it carries (+x, -x, +y, -y), each\n"
      "interface's resultant and eccentricity, and an assembly sequence course by course from\n"
      "the supports with the falsework each step needs. See docs/analysis.md.");
  add_structure_options(*cmd, args->input);
  add_element_options(*cmd, args->input);
  EquilibriumOptions& eq = args->analysis.equilibrium;
  cmd->add_option("--supports", args->supports,
                  "boundary (default with --base-mesh): elements of base faces on its boundary; "
                  "z-below H: elements with a vertex at or below height H; or FILE: element "
                  "numbers from 1")
      ->expected(1, 2)
      ->type_name("RULE");
  cmd->add_option("--density", eq.density, "kg/m^3 (default 2400)")->check(positive_number());
  cmd->add_option("--friction", eq.friction, "Coulomb friction coefficient μ (default 0.6)")
      ->check(non_negative_number());
  cmd->add_option("--cone-sides", eq.cone_sides,
                  "sides of the pyramid inscribed in each friction cone (default 8)")
      ->check(whole_number_at_least(3, ">= 3") & CLI::Range(3, 64));
  cmd->add_flag("--no-sequence", args->no_sequence, "leave out the assembly sequence");
  cmd->add_option("--json", args->json, "write the verdict, margins, forces and sequence as JSON");
  cmd->add_flag("--check", args->check, "exit with status 1 if it does not stand");
  add_quiet_flag(*cmd, args->quiet, "print nothing on success");
  add_threads_option(*cmd, args->threads);
  return [args]() -> int {
    const auto limit = limit_threads(args->threads);
    std::vector<std::filesystem::path> inputs{args->input.structure};
    if (!args->input.base_mesh.empty()) inputs.push_back(args->input.base_mesh);
    if (!args->json.empty()) {
      ensure_not_an_input(args->json, inputs);
      check_output_file(args->json, "--json");
    }
    args->analysis.supports = parse_support_choice(args->supports, !args->input.base_mesh.empty());
    args->analysis.sequence = !args->no_sequence;
    const auto t0 = std::chrono::steady_clock::now();
    const Structure s = read_structure_input(args->input);
    const auto t1 = std::chrono::steady_clock::now();
    const Analysis a = analyze(s, args->analysis);
    const auto t2 = std::chrono::steady_clock::now();
    if (!args->json.empty())
      write_file_atomically(args->json, analysis_to_json(a, s.element_names));
    if (!args->quiet) {
      fmt::print("{}", analysis_summary(a));
      fmt::print("  time: read {:.3f} s, analyze {:.3f} s\n",
                 std::chrono::duration<double>(t1 - t0).count(),
                 std::chrono::duration<double>(t2 - t1).count());
    }
    return args->check && !a.state.stands ? kCheckFailed : kOk;
  };
}

}  // namespace voussoir::cli
