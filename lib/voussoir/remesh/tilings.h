// 2D tilings P for the remesh stage: the 11 Archimedean (uniform) tilings, generated, and
// tiling OBJ files (such as the paper authors' TilePattern/ files), read and checked.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// One of the 11 Archimedean tilings of the plane by regular polygons.
struct ArchimedeanTiling {
  /// Canonical name: the vertex configuration, e.g. "3^2.4.3.4".
  std::string name;
  /// Common name, e.g. "snub square".
  std::string common_name;
  /// Polygon sizes around every vertex, in cyclic order, e.g. {3, 3, 4, 3, 4}.
  std::vector<int> vertex_configuration;
};

/// The 11 Archimedean tilings, in the order of archimedean_tiling_names().
std::vector<ArchimedeanTiling> archimedean_tilings();

/// Canonical names of the 11 Archimedean tilings: "3^6", "4^4", "6^3", "3^4.6", "3^3.4^2",
/// "3^2.4.3.4", "3.4.6.4", "3.6.3.6", "3.12^2", "4.6.12", "4.8^2".
std::vector<std::string> archimedean_tiling_names();

/// The Archimedean tiling that `name` names. Accepted forms (case-insensitive):
/// - a vertex configuration with "." or "-" between the polygon sizes and "^k" for k
///   repetitions, starting anywhere and in either direction: "3^2.4.3.4", "3^2-4-3-4",
///   "3.3.4.3.4", "4.3.4.3.3", "4-8^2", "8.4.8", "12^2.3";
/// - optionally followed by "_DIGITS", as in the authors' file names ("4-8^2_15006");
/// - the authors' file names that are not vertex configurations: "6-4-3" (their 3.4.6.4
///   file) and "3^6-6^2" (their 3.6.3.6 file), and "(3.6)^2";
/// - the common names, with "-", "_" or " " between words: "triangular", "square",
///   "hexagonal", "snub-hexagonal" (or "snub-trihexagonal"), "elongated-triangular",
///   "snub-square", "rhombitrihexagonal", "trihexagonal", "truncated-hexagonal",
///   "truncated-trihexagonal", "truncated-square".
/// Throws std::invalid_argument listing the supported names otherwise (also for the authors'
/// 2-uniform tilings "12-3^3-4", "6-4-3^3" and "6-4-3^4-6": read their OBJ files instead).
ArchimedeanTiling find_archimedean_tiling(std::string_view name);

/// An Archimedean tiling (see find_archimedean_tiling for the names) with unit edge length,
/// covering the rectangle [0, width] x [0, height] of the xy plane (z = 0).
///
/// Tiles: every tile whose interior meets the rectangle's interior, plus the few tiles needed
/// to make the result a topological disk (the missing tiles around a vertex where the chosen
/// ones would touch at that vertex only, and tiles enclosed by chosen ones; rare). So the
/// union of the tiles contains the rectangle, and every tile lies within two tile diameters
/// of it. Covering generously suits the mapping onto a surface, which drops the tiles that
/// fall outside the surface's parameter domain.
/// The tiling's lattice has a vertex at the origin; for "4^4" and integer sizes the tiles are
/// exactly the width x height unit squares of the rectangle.
///
/// Result: faces counter-clockwise seen from +z, vertices shared between tiles (welded), no
/// unused vertices, a manifold and connected polygon mesh, faces in lattice order
/// (row by row), vertices in order of first use. "3^4.6" is chiral; this is one of its two
/// mirror images.
///
/// Throws std::invalid_argument for an unknown name (listing the supported ones), a width or
/// height that is not a positive finite number, and sizes that would need more than 2 million
/// tiles.
PolyMesh archimedean_tiling(std::string_view name, double width, double height);

/// Reads a tiling OBJ file (such as the paper authors' TilePattern/*.obj): a polygon mesh
/// in the xy plane. Checks that every vertex has |z| <= 1e-6 times the xy extent (and sets
/// z = 0), that the mesh is manifold (no edge in more than two faces, no vertex where faces
/// meet at a point only), that no face has zero area, and that faces do not overlap around an
/// edge or a vertex; orients every face counter-clockwise seen from +z (reversing those that
/// are not, keeping their first vertex) and drops vertices used by no face. Throws InputError
/// ("FILE:LINE: problem") otherwise, and for everything read_obj rejects.
PolyMesh read_tiling(const std::filesystem::path& obj);

/// Parses tiling OBJ text as read_tiling() reads a file; `name` stands for the file name in
/// error messages.
PolyMesh parse_tiling(std::string_view text, const std::string& name);

/// The two translations of a periodic unit cell of a tiling.
struct TilingPeriods {
  /// The translations t1 and t2.
  ///@{
  std::array<double, 2> t1{}, t2{};
  ///@}
};

/// The translations of a cell whose bounding box is its period rectangle, (W, 0) and (0, H):
/// found when the cell's tiles fill its bounding box (area to 1e-6) and four copies by them
/// weld into a valid tiling (as read_tiling() checks a file); nothing otherwise (then give the
/// translations).
std::optional<TilingPeriods> rectangular_periods(const PolyMesh& cell);

/// The cell (a tiling in the xy plane, counter-clockwise faces, as read_tiling() returns) copied
/// by i t1 + j t2 over every (i, j) that reaches the box [x0, x1] x [y0, y1] (box = {x0, x1,
/// y0, y1}), coincident vertices welded (within 1e-7 of the cell's size), and checked as
/// read_tiling() checks a file. Throws InputError naming `name` when the copies do not tile
/// (overlaps, non-manifold vertices), for parallel translations, and std::invalid_argument
/// past 2 million tiles.
PolyMesh repeat_tiling(const PolyMesh& cell, const TilingPeriods& periods,
                       const std::array<double, 4>& box, const std::string& name);

}  // namespace voussoir
