// `voussoir evaluate`: contact, gap and overlap errors of a shell structure.
#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <memory>
#include <optional>

#include "commands.h"
#include "structure_input.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/metrics/report.h"
#include "voussoir/shell/assembly.h"
#include "voussoir/shell/structure.h"

namespace voussoir::cli {

namespace {

struct EvaluateArgs {
  StructureInput input;
  std::filesystem::path json, csv;
  std::string definition = "rigorous";
  std::string thresholds;
  bool check = false;
  int worst = 0;
  bool quiet = false;
  int threads = 0;
};

double parse_number(std::string_view s, const std::string& what) {
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v) || v < 0)
    throw InputError("--thresholds", 0,
                     fmt::format("{}: '{}' is not a non-negative number", what, s));
  return v;
}

/// "C_AVG,C_MAX,G_AVG,G_MAX,O_AVG,O_MAX" or any of "c_avg=2,g_max=0.05,...".
Thresholds parse_thresholds(const std::string& text) {
  Thresholds t;
  if (text.empty()) return t;
  std::vector<std::string_view> items;
  std::string_view rest(text);
  while (true) {
    const auto comma = rest.find(',');
    items.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (items[0].find('=') == std::string_view::npos) {
    if (items.size() != kErrors.size())
      throw InputError("--thresholds", 0,
                       fmt::format("expected 6 comma-separated values (C_avg,C_max,G_avg,G_max,"
                                   "O_avg,O_max) or name=value pairs, got {}",
                                   items.size()));
    for (std::size_t i = 0; i < kErrors.size(); ++i)
      t.*kErrors[i].threshold = parse_number(items[i], std::string(kErrors[i].name));
    return t;
  }
  for (std::string_view item : items) {
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError("--thresholds", 0, fmt::format("'{}' is not name=value", item));
    const std::string_view name = item.substr(0, eq);
    bool found = false;
    for (const ErrorDefinition& d : kErrors)
      if (name == d.name)
        t.*d.threshold = parse_number(item.substr(eq + 1), std::string(d.name)), found = true;
    if (!found) {
      std::vector<std::string_view> names;
      for (const ErrorDefinition& d : kErrors) names.push_back(d.name);
      throw InputError(
          "--thresholds", 0,
          fmt::format("unknown threshold '{}' (use {})", name, fmt::join(names, ", ")));
    }
  }
  return t;
}

}  // namespace

Runner add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Measure the contact, gap and overlap errors of a shell structure, exactly.\n"
      "The structure OBJ holds one closed convex element per connected component (any order).\n"
      "With --base-mesh (the polygon mesh it was built on, one element per face) the contacts\n"
      "are the base mesh's interior edges; without it they are found from the geometry: faces\n"
      "of two elements that face each other and overlap (--contact-* options; rigorous\n"
      "definition only). See docs/metrics.md.");
  add_structure_options(*cmd, args->input);
  add_definition_option(
      *cmd, args->definition,
      "rigorous (default): facing faces, gap = hull of the facing faces minus both "
      "elements, averages over contacts; upstream: the paper authors' rules, "
      "which reproduce their Table 1");
  cmd->add_option("--thresholds", args->thresholds,
                  "Eq. 3 thresholds: C_avg,C_max,G_avg,G_max,O_avg,O_max (degrees; fractions of "
                  "the mean element volume), default 2,10,0.005,0.05,0.005,0.05; or name=value "
                  "pairs such as c_max=5,g_avg=0.01");
  cmd->add_option("--json", args->json, "write the summary and every contact as JSON");
  cmd->add_option("--csv", args->csv, "write one row per contact as CSV");
  add_element_options(*cmd, args->input);
  cmd->add_option("--worst", args->worst,
                  "print the N worst contacts of each metric: elements, file components, faces, "
                  "base edge and position")
      ->type_name("N")
      ->check(whole_number_at_least(0, ">= 0"));
  cmd->add_flag("--check", args->check, "exit with status 1 if any threshold fails");
  add_quiet_flag(*cmd, args->quiet, "print nothing on success");
  add_threads_option(*cmd, args->threads);
  return [args]() -> int {
    const auto limit = limit_threads(args->threads);
    std::vector<std::filesystem::path> inputs{args->input.structure};
    if (!args->input.base_mesh.empty()) inputs.push_back(args->input.base_mesh);
    for (const auto& [out, option] : {std::pair{&args->json, "--json"}, {&args->csv, "--csv"}})
      if (!out->empty()) {
        ensure_not_an_input(*out, inputs);
        check_output_file(*out, option);
      }
    MetricOptions options;
    options.definition = *parse_metric_definition(args->definition);
    options.thresholds = parse_thresholds(args->thresholds);
    const auto t0 = std::chrono::steady_clock::now();
    if (args->input.base_mesh.empty() && options.definition == MetricDefinition::kUpstream)
      throw InputError("--definition", 0,
                       "the upstream definition needs --base-mesh (it uses each element's caps "
                       "and the base edges); without a base mesh use the rigorous one");
    const Structure s = read_structure_input(args->input);
    const auto t1 = std::chrono::steady_clock::now();
    const Metrics m = evaluate(s, options);
    const auto t2 = std::chrono::steady_clock::now();
    if (!args->json.empty()) write_file_atomically(args->json, metrics_to_json(m, s.element_names));
    if (!args->csv.empty()) write_file_atomically(args->csv, contacts_to_csv(m));
    if (!args->quiet) {
      fmt::print("{}", metrics_table(m));
      if (args->input.base_mesh.empty() && s.contacts.empty() && s.elements.size() > 1)
        fmt::print(
            "  no two of the {} elements touch as --contact-angle {:g}, --contact-distance {:g} "
            "and --contact-overlap {:g} ask; loosen them if they should\n",
            s.elements.size(), args->input.contacts.max_angle_deg,
            args->input.contacts.max_distance, args->input.contacts.min_overlap);
      if (args->worst > 0) fmt::print("{}", worst_contacts_table(m, args->worst, s.element_names));
      fmt::print("  time: read {:.3f} s, evaluate {:.3f} s\n",
                 std::chrono::duration<double>(t1 - t0).count(),
                 std::chrono::duration<double>(t2 - t1).count());
    }
    return args->check && !m.pass.all() ? kCheckFailed : kOk;
  };
}

}  // namespace voussoir::cli
