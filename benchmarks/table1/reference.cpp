// voussoir_table1: the regression reference (benchmarks/table1_reference.json).
#include <cmath>
#include <map>

#include "table1.h"
#include "voussoir/metrics/detail/error_json.h"

namespace voussoir::table1 {

ordered_json make_reference(const std::vector<RowResult>& rows, const Options& o) {
  ordered_json j;
  j["about"] =
      "Reference values of voussoir_table1 (scripts/bench table1): K_S and the six rigorous errors "
      "of the final "
      "structure per row and variant, produced by this project. `scripts/bench table1 --quick "
      "--check-reference` "
      "fails when K_S grows, Eq. 3 breaks, or (at the same K_S) an error grows by more than the "
      "relative "
      "tolerance; regenerate with `scripts/bench table1 --quick --write-reference`.";
  j["options"] = options_json(o);
  ordered_json list = ordered_json::array();
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    ordered_json vs = ordered_json::object();
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) continue;
      ordered_json x;
      x["input"] = v.input;
      x["K_S"] = v.ks > 0 ? ordered_json(v.ks) : ordered_json(nullptr);
      x.update(errors_json(v.rigorous));
      if (base_variant(v.variant) == "ours" && v.fidelity.known()) {
        x["max_distance_h"] = v.fidelity.max_distance;
        x["distance_bound_h"] = v.distance_bound;
      }
      vs[v.variant] = std::move(x);
    }
    list.push_back({{"row", r.paper.index},
                    {"surface", r.paper.surface},
                    {"input", r.paper.input_stem()},
                    {"variants", std::move(vs)}});
  }
  j["rows"] = std::move(list);
  return j;
}

/// Compares the run with the reference. Returns true when nothing got worse.
bool check_reference(const std::vector<RowResult>& rows, const ordered_json& ref,
                     const Options& o) {
  if (ref.contains("options") && ref["options"] != options_json(o)) {
    std::fprintf(
        stderr,
        "table1: the reference was made with options %s, this run uses %s: not comparable\n",
        ref["options"].dump().c_str(), options_json(o).dump().c_str());
    return false;
  }
  std::map<std::string, const ordered_json*> by_input;
  for (const auto& r : ref.at("rows")) by_input[r.at("input").get<std::string>()] = &r;
  int compared = 0, worse = 0, better = 0;
  std::vector<std::string> notes;
  for (const RowResult& r : rows) {
    const std::string name =
        fmt::format("#{} {} ({})", r.paper.index, r.paper.surface, r.paper.input_stem());
    const auto it = by_input.find(r.paper.input_stem());
    if (!r.skipped.empty()) {
      if (it != by_input.end())
        notes.push_back(fmt::format("{}: skipped ({}), not compared", name, r.skipped));
      continue;
    }
    if (it == by_input.end()) {
      notes.push_back(fmt::format("{}: not in the reference", name));
      continue;
    }
    const ordered_json& rv = it->second->at("variants");
    for (const VariantResult& v : r.variants) {
      const std::string what = name + " " + v.variant;
      if (!rv.contains(v.variant)) {
        notes.push_back(what + ": not in the reference");
        continue;
      }
      const ordered_json& x = rv[v.variant];
      if (x.contains("input") && x["input"].get<std::string>() != v.input) {
        notes.push_back(fmt::format("{}: input {}, the reference's is {}: not compared", what,
                                    v.input, x["input"].get<std::string>()));
        continue;
      }
      if (!v.ok()) {
        std::fprintf(stderr, "  WORSE  %s: failed (%s); the reference has values\n", what.c_str(),
                     v.error.c_str());
        ++worse;
        continue;
      }
      ++compared;
      int ks_change = 0;  // -1 better, +1 worse
      if (!x["K_S"].is_null()) {
        const int ref_ks = x["K_S"].get<int>();
        if (v.ks > ref_ks) {
          std::fprintf(stderr, "  WORSE  %s: K_S %d, reference %d\n", what.c_str(), v.ks, ref_ks);
          ++worse;
          ks_change = 1;
        } else if (v.ks < ref_ks) {
          std::fprintf(stderr, "  better %s: K_S %d, reference %d\n", what.c_str(), v.ks, ref_ks);
          ++better;
          ks_change = -1;
        }
      }
      if (x.value("eq3", false) && !v.rigorous->eq3) {
        std::fprintf(stderr, "  WORSE  %s: Eq. 3 fails; it holds in the reference\n", what.c_str());
        ++worse;
      }
      if (base_variant(v.variant) == "ours" &&
          !v.faithful) {  // a reuse figure that left the surface
        std::fprintf(stderr,
                     "  WORSE  %s: the optimized mesh is %.3g h from the surface, planar to "
                     "%.3g h: beyond its bounds (%.3g h, %.3g h)\n",
                     what.c_str(), v.fidelity.max_distance, v.fidelity.worst_planarity,
                     v.distance_bound, v.planarity_bound);
        ++worse;
      }
      if (ks_change < 0) continue;  // fewer templates: the errors describe another structure
      const ordered_json now_json = errors_json(v.rigorous);
      for (const voussoir::ErrorDefinition& d : voussoir::kErrors) {
        const std::string k(d.json_key);
        if (x[k].is_null()) continue;
        const double ref_v = x[k].get<double>(), now = now_json[k].get<double>();
        const double slack = o.check_rel_tol * std::abs(ref_v) + 1e-300;
        if (now > ref_v + slack || std::isnan(now)) {
          std::fprintf(stderr, "  WORSE  %s: %s %.17g, reference %.17g (+%.3g relative)\n",
                       what.c_str(), k, now, ref_v,
                       ref_v != 0 ? (now - ref_v) / std::abs(ref_v) : kInf);
          ++worse;
        } else if (now < ref_v - slack) {
          std::fprintf(stderr, "  better %s: %s %.17g, reference %.17g\n", what.c_str(), k, now,
                       ref_v);
          ++better;
        }
      }
    }
  }
  for (const auto& n : notes) std::fprintf(stderr, "  note   %s\n", n.c_str());
  if (worse > 0) {
    std::fprintf(stderr,
                 "table1: reference check FAILED: %d value(s) worse than %s (%d row-variants "
                 "compared, relative "
                 "tolerance %g)\n",
                 worse, o.reference.string().c_str(), compared, o.check_rel_tol);
    return false;
  }
  std::fprintf(stderr, "table1: reference check passed (%d row-variants compared against %s)\n",
               compared, o.reference.string().c_str());
  if (better > 0)
    std::fprintf(stderr,
                 "table1: %d value(s) improved on the reference: regenerate it with `scripts/bench "
                 "table1 --quick "
                 "--write-reference` and commit benchmarks/table1_reference.json\n",
                 better);
  return true;
}

}  // namespace voussoir::table1
