// `voussoir analyze`: will it stand, and can it be built — the equilibrium of a structure
// under self-weight, its margin against horizontal load and an assembly sequence with
// falsework (docs/analysis.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "voussoir/analysis/equilibrium.h"
#include "voussoir/analysis/sequence.h"
#include "voussoir/analysis/supports.h"

namespace voussoir {

/// What analyze() computes and how: the equilibrium options, the supports, what else.
struct AnalysisOptions {
  EquilibriumOptions equilibrium;  ///< density, gravity, up, friction
  SupportChoice supports;          ///< which blocks are fixed
  bool sequence = true;            ///< also the assembly sequence
  /// The geometric safety factor and the most central state (else the verdict's state).
  bool safety = true;
  /// How many of the failing interfaces analysis_summary() names (all are in the JSON).
  int worst = 3;
};

/// The four horizontal directions the margin is measured in: plus and minus the two
/// coordinate axes perpendicular to up (+x, -x, +y, -y for +z up).
std::array<Vec3, 4> load_directions(Vec3 up);

/// Everything analyze() finds: the model, the verdict, the margins and the sequence.
struct Analysis {
  AnalysisOptions options;  ///< the options it ran with
  EquilibriumModel model;   ///< the blocks, their interfaces and supports
  /// The abutment's block in the model (SupportRule::kAbutment), -1 without one; it is the
  /// last block, after the structure's elements.
  int abutment = -1;
  /// Under self-weight: the verdict and falsework, and (with options.safety) the most
  /// central state's resultants.
  EquilibriumState state;
  /// With options.safety: geometric_safety_factor(), and the central margin of the most central
  /// state (0 when it does not stand).
  ///@{
  double safety_factor = -1, central_margin = 0;
  ///@}
  /// Where it fails (least_infeasible), when it does not stand.
  Failure failure;
  /// The largest horizontal load factor along each of load_directions(up) (-1: it does not
  /// stand under self-weight).
  std::array<double, 4> load_factors{-1, -1, -1, -1};
  AssemblySequence sequence;  ///< when options.sequence
};

/// The margin: the least of the load factors, and its direction's index.
std::pair<double, int> margin(const Analysis& analysis);

/// The equilibrium model of a structure with the options' supports: the abutment (or footing)
/// added as the last block when the rule has one, its index in `abutment` (else -1). Throws
/// InputError for a support choice that does not fit the structure.
EquilibriumModel analysis_model(const Structure& structure, const AnalysisOptions& options,
                                int& abutment);

/// Chooses the supports, builds the model and solves it (the LPs in parallel; the result does
/// not depend on the number of threads). Throws InputError for a support choice that does not
/// fit the structure, std::invalid_argument for options out of range.
Analysis analyze(const Structure& structure, const AnalysisOptions& options);

/// JSON: options, counts, supports, the verdict, the load factors, every interface's
/// resultant and the assembly sequence. Elements are numbered from 0, as in the metrics' JSON,
/// the abutment -1; lengths in the structure's units, forces in N.
std::string analysis_to_json(const Analysis& analysis,
                             const std::vector<std::string>& element_names = {});

/// A readable summary (several lines, each ending with a newline); elements numbered from 1.
std::string analysis_summary(const Analysis& analysis);

}  // namespace voussoir
