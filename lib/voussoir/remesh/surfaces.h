// Procedural guiding surfaces for the remesh stage: triangle meshes of disk topology
// (a dome, vaults, saddles) fine and regular enough to be parameterized.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

// Every surface below is a triangle mesh of disk topology (one boundary loop), its triangles
// counter-clockwise about the surface normal, which points up (+z) or outward (away from a
// dome's centre or a vault's axis). The boundary rests on the plane z = 0 where the surface
// has springings (dome, vaults); saddles are centred at the origin. Lengths are in model
// units, angles in degrees. `resolution` sets the number of segments across the surface
// (documented per surface); triangles are close to equilateral (disks) or right isosceles
// (rectangular patches), never slivers. Invalid arguments (non-positive or non-finite lengths,
// angles out of range, resolution below the minimum or above 1000) throw
// std::invalid_argument naming the argument, its range and the value.

/// Spherical cap of the sphere of radius `radius`, from its apex (0, 0, h) down to the polar
/// angle `cap_angle_deg` in (0°, 180°) (90°: a hemisphere), rim on z = 0 (h = r (1 - cos θ)).
/// `resolution` (>= 1) concentric rings of vertices, equally spaced in polar angle, around
/// the apex; ring k has about 6 k vertices (rounded to a multiple of 6 from the ring's
/// length), so the triangles are near-equilateral. Default: about 3300 triangles.
PolyMesh dome_surface(double radius = 10, double cap_angle_deg = 60, int resolution = 24);

/// Flat disk of radius `radius` in the plane z = 0, centred at the origin, with
/// `resolution` (>= 1) rings of 6 k vertices (the hexagonal disk: 6 n² triangles).
PolyMesh disk_surface(double radius = 5, int resolution = 24);

/// Half cylinder of radius `radius` about the y axis, from y = 0 to y = `length`: the points
/// (r sin φ, y, r cos φ), φ in [-90°, 90°], springing lines on z = 0. `resolution` (>= 2)
/// segments along the half circle; the number along y follows from the arc spacing.
PolyMesh barrel_vault_surface(double radius = 5, double length = 10, int resolution = 48);

/// Catenary vault: the catenary arch z(x) = a (cosh(s / 2a) - cosh(x / a)) through the feet
/// (±span/2, 0, 0) and the crown (0, 0, rise), extruded along y from 0 to `depth`.
/// `resolution` (>= 2) segments of equal arc length along the arch; the number along y
/// follows from that spacing.
PolyMesh catenary_vault_surface(double span = 10, double rise = 5, double depth = 10,
                                int resolution = 48);

/// Hyperbolic paraboloid z = k x y over the square [-size/2, size/2]², k = 4 height / size²
/// (the corners at z = ±height; height >= 0, 0 is a flat square). Its edges are straight.
/// `resolution` (>= 1) squares per side, each split into two triangles (diagonals alternate
/// like a checkerboard): 2 n² triangles.
PolyMesh hypar_surface(double size = 10, double height = 2, int resolution = 40);

/// Monkey saddle z = k (x³ - 3 x y²) over the disk of radius `radius`, k = height / r³
/// (|z| <= height on the rim; height >= 0). `resolution` (>= 1) rings as for the dome.
PolyMesh monkey_saddle_surface(double radius = 5, double height = 1.5, int resolution = 24);

/// One parameter of a named surface.
struct SurfaceParameter {
  std::string name;          ///< as on the command line, without "--" (e.g. "cap-angle")
  double default_value = 0;  ///< its value when not given
  std::string help;          ///< one line, with the unit
  bool integer = false;      ///< whole numbers only (resolution)
};

/// A procedural surface that make_surface() can build by name.
struct SurfaceKind {
  std::string name;  ///< "dome", "disk", "barrel-vault", "catenary-vault", "hypar", "monkey-saddle"
  std::string help;  ///< one line
  std::vector<SurfaceParameter> parameters;  ///< its parameters, with defaults
};

/// The surfaces make_surface() knows, in a fixed order, with their parameters and defaults.
const std::vector<SurfaceKind>& surface_kinds();

/// Parameter values by name (missing ones take their defaults).
using SurfaceParameters = std::map<std::string, double, std::less<>>;

/// Builds the surface `name` (see surface_kinds()) with the given parameters. Throws
/// std::invalid_argument for an unknown name (listing the known ones), a parameter the
/// surface does not have (listing its parameters), a non-integer value of an integer
/// parameter, or a value the surface function rejects.
PolyMesh make_surface(std::string_view name, const SurfaceParameters& parameters = {});

}  // namespace voussoir
