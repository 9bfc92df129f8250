// Rigid-block equilibrium of a structure under self-weight (DESIGN.md, "Equilibrium"): at each
// vertex of each interface polygon a compressive force inside a linearized Coulomb cone; the
// supports are fixed blocks; the equilibrium LP is solved by CLP. See docs/analysis.md.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/geometry/vec3.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// The mass properties of an element, from its face loops (divergence theorem, doubles).
struct BlockMass {
  double volume = 0;
  Vec3 centroid;
  double size = 0;  ///< the diagonal of its bounding box
};

/// The mass properties of an element (its faces must bound it, as Element::faces do).
BlockMass block_mass(const Element& element);

/// Where two elements press on each other: the area their facing faces share (shared_area).
struct Interface {
  std::array<int, 2> element{-1, -1};
  int contact = -1;  ///< its index in Structure::contacts
  /// Unit normal, out of element[0] into element[1]: a compressive force on element[1] points
  /// along it.
  Vec3 normal;
  /// The shared polygon(s); the forces act at their vertices.
  std::vector<std::vector<Vec3>> polygons;
  Vec3 centroid;
  double area = 0;
};

/// The interfaces of a structure's contacts whose facing faces share some area, in contact
/// order.
std::vector<Interface> structure_interfaces(const Structure& structure);

/// The blocks, their interfaces and which blocks are supports (fixed).
struct EquilibriumModel {
  std::vector<BlockMass> blocks;
  std::vector<Interface> interfaces;
  std::vector<char> support;  ///< per block: 1 = fixed
};

/// Builds the model of a structure with the given supports (one flag per element). Throws
/// std::invalid_argument when the flags do not match the elements.
EquilibriumModel equilibrium_model(const Structure& structure, const std::vector<char>& support);

struct EquilibriumOptions {
  double density = 2400;  ///< kg/m^3 (stone, concrete)
  double gravity = 9.81;  ///< m/s^2, along -up
  /// The vertical: a coordinate axis (+z by default; the authors' models are mostly +y up).
  Vec3 up{0, 0, 1};
  double friction = 0.6;  ///< Coulomb coefficient μ
  /// Sides of the pyramid that linearizes the friction cone, inscribed in it (so it never
  /// allows more friction than μ), one edge along the interface's steepest descent.
  int cone_sides = 8;
  /// Corners of an interface polygon closer than this fraction of its diameter to the previous
  /// one carry no force of their own (fewer unknowns; the polygon only shrinks).
  double point_spacing = 0.05;
};

/// Throws std::invalid_argument for options out of range (and an up that is not a
/// coordinate axis).
void check_options(const EquilibriumOptions& options);

/// "+x", "-x", "+y", "-y", "+z" or "-z" for a coordinate axis.
std::string axis_name(Vec3 axis);
/// The axis of axis_name(); nullopt for any other text.
std::optional<Vec3> parse_axis(std::string_view text);

/// The force one interface transmits, on element[1] (element[0] gets its opposite).
struct InterfaceResultant {
  int interface = -1;
  Vec3 force;               ///< N
  double normal_force = 0;  ///< N, compressive along Interface::normal
  double shear_force = 0;   ///< N
  Vec3 centre;              ///< where the resultant of the normal forces acts
  /// The twisting moment about the normal through `centre` (N·length): with it the force at
  /// `centre` is the whole wrench the interface transmits.
  double torsion = 0;
  /// Its distance from the interface's centroid, and that distance over the distance from the
  /// centroid to the polygon's edge in the same direction (1: on the edge, a hinge).
  double eccentricity = 0;
  double eccentricity_ratio = 0;
};

/// The least falsework for the placed blocks: which of them need temporary support so that
/// the rest stands, from the LP that minimises the falsework's wrenches (each in units of the
/// block's weight and size), and the falsework's total force.
struct Falsework {
  std::vector<int> blocks;  ///< ascending
  double force = 0;         ///< N, the sum of the falsework forces' magnitudes
};

/// An equilibrium state, when one exists.
struct EquilibriumState {
  bool stands = false;
  /// The least falsework the blocks need (least_falsework): none exactly when they stand.
  Falsework falsework;
  /// An admissible state (the one the LP finds), one resultant per interface in the program
  /// (empty when it does not stand).
  std::vector<InterfaceResultant> resultants;
};

/// Whether the blocks stand under self-weight plus, when load is given, a load of
/// load·(its weight) on every block at its centroid (horizontal: perpendicular to up). `placed`
/// (optional, one flag per block) leaves out the blocks not placed yet.
EquilibriumState solve_equilibrium(const EquilibriumModel& model, const EquilibriumOptions& options,
                                   Vec3 load = {}, const std::vector<char>& placed = {});

/// The largest factor λ for which the blocks stand under self-weight plus λ·weight horizontally
/// along `direction` (a unit vector perpendicular to up), from the barrier's interior solution
/// (to its tolerance: within 2.2e-7 relative of the exact vertex value on a 500-voussoir dome,
/// docs/analysis.md); -1 when they do not stand under self-weight, `cap` when they stand at
/// λ = cap.
double largest_load_factor(const EquilibriumModel& model, const EquilibriumOptions& options,
                           Vec3 direction, double cap = 100);

/// largest_load_factor() of blocks known to stand under self-weight (solve_equilibrium), without
/// checking that again: the barrier without crossover that finds λ does not prove infeasibility.
double standing_load_factor(const EquilibriumModel& model, const EquilibriumOptions& options,
                            Vec3 direction, double cap = 100);

/// The falsework the placed blocks need (none when they stand on their own).
Falsework least_falsework(const EquilibriumModel& model, const EquilibriumOptions& options,
                          const std::vector<char>& placed);

}  // namespace voussoir
