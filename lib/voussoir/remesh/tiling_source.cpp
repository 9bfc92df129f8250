#include "voussoir/remesh/tiling_source.h"

#include <stdexcept>

#include "voussoir/io/input_error.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {
namespace {

/// Overloaded lambdas for std::visit.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// The cell repeated over the square of side `reach` about its centre.
PolyMesh repeated(const RepeatedCell& r, double reach) {
  const std::optional<TilingPeriods> p = r.periods ? r.periods : rectangular_periods(r.cell);
  if (!p)
    throw InputError("--repeat", 0,
                     "the tiling file is not periodic by its bounding box (its tiles do not fill "
                     "it, or four copies side by side do not fit together); give its two "
                     "translations as --repeat X1,Y1,X2,Y2");
  const double half = 0.5 * reach;
  return repeat_tiling(centred_tiling(r.cell), *p, {-half, half, -half, half}, "--repeat");
}

}  // namespace

bool has_tiling(const TilingSource& source) {
  return std::visit(Overloaded{[](const std::monostate&) { return false; },
                               [](const NamedTiling& n) { return !n.name.empty(); },
                               [](const GivenTiling& g) { return !g.tiling.faces.empty(); },
                               [](const RepeatedCell& r) { return !r.cell.faces.empty(); }},
                    source);
}

PolyMesh tiling_covering(const TilingSource& source, double reach) {
  if (!has_tiling(source)) throw std::invalid_argument("no tiling given");
  return std::visit(Overloaded{[](const std::monostate&) -> PolyMesh { return {}; },
                               [&](const NamedTiling& n) {
                                 return archimedean_tiling(n.name, reach + 4, reach + 4);
                               },
                               [](const GivenTiling& g) { return g.tiling; },
                               [&](const RepeatedCell& r) { return repeated(r, reach); }},
                    source);
}

PolyMesh centred_tiling(PolyMesh tiling) {
  if (tiling.vertices.empty()) throw std::invalid_argument("the tiling has no vertices");
  const auto [lo, hi] = bounding_box(tiling.vertices);
  const Vec3 c = 0.5 * (lo + hi);
  for (Vec3& p : tiling.vertices) p = {p.x - c.x, p.y - c.y, 0};
  return tiling;
}

}  // namespace voussoir
