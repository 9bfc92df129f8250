// Where a run's tiling comes from: an Archimedean tiling by name, a tiling file, or a periodic
// cell repeated over the surface. One type, dispatched once (tiling_covering).
#pragma once

#include <optional>
#include <string>
#include <variant>

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir {

/// One of the 11 Archimedean tilings (find_archimedean_tiling's names), generated as large as
/// the surface needs.
struct NamedTiling {
  std::string name;  ///< e.g. "4^4", "3^2.4.3.4", "snub-square"
};

/// A tiling used as given (e.g. read_tiling() of the authors' TilePattern files).
struct GivenTiling {
  PolyMesh tiling;  ///< in the xy plane, as read_tiling() returns it
};

/// A periodic unit cell, repeated over the surface.
struct RepeatedCell {
  PolyMesh cell;  ///< in the xy plane, as read_tiling() returns it
  /// Its two translations; none: by its bounding box (rectangular_periods()).
  std::optional<TilingPeriods> periods;
};

/// Where a tiling comes from; std::monostate when none is given.
using TilingSource = std::variant<std::monostate, NamedTiling, GivenTiling, RepeatedCell>;

/// Whether a tiling is given.
bool has_tiling(const TilingSource& source);

/// The tiling `source` gives, covering a square `reach` wide (tiling units) about the tiling's
/// bounding-box centre: an Archimedean tiling generated reach + 4 wide, a given tiling as it
/// is, a cell centred and repeated over the square. Throws std::invalid_argument when no
/// tiling is given, InputError ("--repeat") when a cell has no translations given and is not
/// periodic by its bounding box.
PolyMesh tiling_covering(const TilingSource& source, double reach);

/// The tiling moved so that its bounding box is centred on the origin (z = 0). Throws
/// std::invalid_argument when it has no vertices.
PolyMesh centred_tiling(PolyMesh tiling);

}  // namespace voussoir
