// Contact, gap and overlap errors of a shell structure (the paper's Eq. 3 metrics), exact.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/metrics/error_summary.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// Which definition of the metrics to use (see docs/metrics.md).
enum class MetricDefinition {
  /// The project's definition: facing faces only; gap = vol(H \ (S_i ∪ S_j)) with H the hull
  /// of the two facing faces; averages over contacts.
  kRigorous,
  /// How the paper authors' code computes Table 1: contact = min over all side-face pairs;
  /// gap only without overlap, as a hexahedron between the facing faces' cap corners;
  /// averages over all base edges.
  kUpstream,
};

/// "rigorous" or "upstream".
std::string_view to_string(MetricDefinition d);
/// Parses "rigorous" / "upstream".
std::optional<MetricDefinition> parse_metric_definition(std::string_view s);

/// How evaluate() measures: the definition of the metrics and the thresholds of Eq. 3.
struct MetricOptions {
  /// The definition of the metrics.
  MetricDefinition definition = MetricDefinition::kRigorous;
  /// The thresholds of Eq. 3.
  Thresholds thresholds;
};

/// The errors at one contact.
struct ContactMetrics {
  int base_edge = -1;  ///< -1 for contacts found from the geometry (no base mesh)
  /// The two elements.
  std::array<int, 2> element{-1, -1};
  std::array<int, 2> face{-1, -1};       ///< the facing faces (Element::faces)
  std::array<int, 2> component{-1, -1};  ///< the elements' connected components in the file
  /// Where it is: the base edge's midpoint, or the centroid of the shared area.
  Vec3 position;
  double contact_deg = 0;  ///< C_ij, degrees
  double gap = 0;          ///< G_ij, fraction of the mean element volume
  double overlap = 0;      ///< O_ij, fraction of the mean element volume
};

/// Each quantity of kErrorQuantities as one contact measures it, in that order.
inline constexpr std::array<double ContactMetrics::*, kErrorQuantities.size()> kContactErrors{
    &ContactMetrics::contact_deg, &ContactMetrics::gap, &ContactMetrics::overlap};

/// The metrics of a structure. Every value is the double nearest to the exact value
/// (volumes as exact rationals; angles correctly rounded through MPFR).
struct Metrics {
  /// The definition of the metrics.
  MetricDefinition definition = MetricDefinition::kRigorous;
  /// The thresholds of Eq. 3.
  Thresholds thresholds;
  /// The number of elements.
  int element_count = 0;
  /// The number of contacts.
  int contact_count = 0;
  /// The number of edges of the base mesh, boundary included.
  int base_edge_count = 0;
  double mean_element_volume = 0;  ///< V̄, the mean element volume
  ErrorSummary errors;             ///< errors.eq3 == pass.all()
  /// Which Eq. 3 conditions hold.
  ThresholdCheck pass;
  /// The errors at each contact.
  std::vector<ContactMetrics> contacts;
  /// Contacts whose volumes double-double enclosures could not round correctly and that were
  /// recomputed with high-precision enclosures (refined), and of those the ones that needed
  /// exact rationals. Diagnostics: the results are exact either way.
  ///@{
  int refined_contacts = 0;
  int exact_contacts = 0;
  ///@}
  /// Non-convex elements evaluated as the solids their faces bound: as convex pieces
  /// (Element::pieces) or as CGAL Nef polyhedra (Element::solid).
  int solid_elements = 0;
  /// Of those, the ones evaluated as CGAL Nef polyhedra (slow; their contacts count as
  /// exact).
  int nef_elements = 0;
};

/// Evaluates the contact, gap and overlap errors of every contact and their averages and
/// maxima, and checks them against the thresholds. Runs in parallel over contacts; the
/// result does not depend on the number of threads.
Metrics evaluate(const Structure& structure, const MetricOptions& options = {});

}  // namespace voussoir
