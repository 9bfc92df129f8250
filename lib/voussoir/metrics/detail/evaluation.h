// Internal: the pieces evaluate() and IncrementalEvaluator share — per-element volume
// enclosures, per-contact raw errors, and the aggregation of cached ones into Metrics.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/exact_vector.h"
#include "voussoir/geometry/rational.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/structure.h"

namespace voussoir::detail {

/// An element's volume: a certified enclosure, and the exact value once something needed it.
struct ElementVolume {
  certified::ApproxDD enclosure;
  std::optional<Rational> exact;
};

/// The parts of a contact's errors before normalisation. The angle fields depend only on the
/// two elements; the volume enclosures may be made more precise later (refinement), which
/// never changes the rounded results.
struct ContactRaw {
  double contact_deg = 0;
  ExactVec3 contact_u, contact_w;  ///< the two vectors whose angle is the contact error
  certified::ApproxDD contact_dd;  ///< the contact error as an enclosure (for the mean)
  certified::ApproxDD overlap_volume;
  certified::ApproxDD gap_volume;
  /// Exact (gap, overlap) volumes, when the enclosures were not tight enough.
  std::optional<std::pair<Rational, Rational>> exact;
  /// How the volumes are known: 0 double-double enclosures, 1 high-precision enclosures,
  /// 2 exactly.
  int level = 0;
};

/// Volume enclosures of the elements `which` of `s` (in parallel), in that order.
std::vector<ElementVolume> element_volumes(const Structure& s, std::span<const int> which);

/// The sum of the volume enclosures, in index order.
certified::ApproxDD total_volume(std::span<const ElementVolume> volumes);

/// Evaluates the contacts `which` of `s` (in parallel), in that order. `total` is the sum of
/// the element volume enclosures; it decides which gap enclosures are tight enough to keep.
/// Rethrows the exception of the first contact (in `which` order) that failed.
std::vector<ContactRaw> evaluate_contacts(const Structure& s, MetricDefinition def,
                                          const certified::ApproxDD& total,
                                          std::span<const std::size_t> which);

/// Throws std::invalid_argument when the definition cannot be applied to the structure: the
/// upstream one needs caps (a base mesh).
void check_definition_applies(const Structure& s, MetricDefinition definition);

/// The metrics of `s` from its cached element volumes and contact raws (indexed like
/// s.elements and s.contacts): V̄, correctly rounded ratios, maxima and means. Refines loose
/// raws in place and fills in exact volumes where the enclosures cannot decide a rounding.
Metrics aggregate(const Structure& s, const MetricOptions& options,
                  std::vector<ElementVolume>& volumes, std::vector<ContactRaw>& raws);

}  // namespace voussoir::detail
