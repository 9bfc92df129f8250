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
  double volume = 0;  ///< in model units cubed
  Vec3 centroid;      ///< the centre of mass
  double size = 0;    ///< the diagonal of its bounding box
};

/// The mass properties of an element (its faces must bound it, as Element::faces do).
BlockMass block_mass(const Element& element);

/// Where two elements press on each other: the area their facing faces share (shared_area).
struct Interface {
  std::array<int, 2> element{-1, -1};  ///< the two elements
  int contact = -1;                    ///< its index in Structure::contacts
  /// Unit normal, out of element[0] into element[1]: a compressive force on element[1] points
  /// along it.
  Vec3 normal;
  /// The shared polygon(s); the forces act at their vertices.
  std::vector<std::vector<Vec3>> polygons;
  Vec3 centroid;    ///< the centroid of the shared area
  double area = 0;  ///< the shared area
};

/// The interfaces of a structure's contacts whose facing faces share some area, in contact
/// order.
std::vector<Interface> structure_interfaces(const Structure& structure);

/// The blocks, their interfaces and which blocks are supports (fixed).
struct EquilibriumModel {
  std::vector<BlockMass> blocks;      ///< the elements' masses, then any abutment's
  std::vector<Interface> interfaces;  ///< the interfaces between them
  std::vector<char> support;          ///< per block: 1 = fixed
};

/// Builds the model of a structure with the given supports (one flag per element). Throws
/// std::invalid_argument when the flags do not match the elements.
EquilibriumModel equilibrium_model(const Structure& structure, const std::vector<char>& support);

/// The physics of the equilibrium programs and their discretisation of the interfaces.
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
  int interface = -1;       ///< its index in EquilibriumModel::interfaces
  Vec3 force;               ///< N
  double normal_force = 0;  ///< N, compressive along Interface::normal
  double shear_force = 0;   ///< N
  Vec3 centre;              ///< where the resultant of the normal forces acts
  /// The twisting moment about the normal through `centre` (N·length): with it the force at
  /// `centre` is the whole wrench the interface transmits.
  double torsion = 0;
  /// Its distance from the interface's centroid, and that distance over the distance from the
  /// centroid to the polygon's edge in the same direction (1: on the edge, a hinge).
  ///@{
  double eccentricity = 0;
  double eccentricity_ratio = 0;
  ///@}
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
  bool stands = false;  ///< an admissible state exists
  /// The least falsework the blocks need (least_falsework): none exactly when they stand.
  Falsework falsework;
  /// An admissible state (the one the LP finds), one resultant per interface in the program
  /// (empty when it does not stand).
  std::vector<InterfaceResultant> resultants;
};

/// Every interface scaled about its centroid and its friction coefficient scaled, for the
/// safety factors: the forces act at centroid + joints·(corner - centroid), inside pyramids of
/// friction·μ.
struct InterfaceScaling {
  double joints = 1;    ///< the factor of the interfaces about their centroids
  double friction = 1;  ///< the factor of the friction coefficient
};

/// Whether the blocks stand under self-weight plus, when load is given, a load of
/// load·(its weight) on every block at its centroid (horizontal: perpendicular to up). `placed`
/// (optional, one flag per block) leaves out the blocks not placed yet.
EquilibriumState solve_equilibrium(const EquilibriumModel& model, const EquilibriumOptions& options,
                                   Vec3 load = {}, const std::vector<char>& placed = {},
                                   InterfaceScaling scaling = {});

/// Whether the blocks stand under self-weight (plus load·weight, as in solve_equilibrium) with
/// every interface scaled (the least falsework's value from the barrier's interior solution
/// decides).
bool stands_scaled(const EquilibriumModel& model, const EquilibriumOptions& options,
                   InterfaceScaling scaling, Vec3 load = {});

/// The safety factors' default cap: beyond it (Heyman suggests 2 to 3 for masonry) a shell is
/// wedged between its supports, and the programs there are the slowest (the authors'
/// 475-element Cylinder analysed in 22.7 s with a cap of 16, 2.66 s with 8).
inline constexpr double kSafetyCap = 8;

/// Heyman's geometric safety factor: the largest k for which the blocks stand with every
/// interface shrunk about its centroid by 1/k (friction unchanged). At least 1 exactly when
/// they stand; below 1 it says how much larger the interfaces would have to be. Searched
/// between 1/cap and cap (doubling or halving from 1, then a secant on the least falsework in
/// 1/k with bisection as its safeguard; docs/analysis.md) to 2e-3 relative, the value returned
/// standing: cap when they stand at cap, 0 when they do not even with interfaces cap times as
/// large. `stands`, when known, is the verdict at k = 1.
double geometric_safety_factor(const EquilibriumModel& model, const EquilibriumOptions& options,
                               std::optional<bool> stands = std::nullopt, double cap = kSafetyCap);

/// The most central admissible state of blocks that stand: the largest k (the central margin,
/// to 2e-3 relative) for which they stand with every interface shrunk about its centroid by
/// 1/k and every friction coefficient divided by k, and the state the LP finds there (a vertex
/// of that program). Its eccentricity ratios are at most 1/k and its shear forces at most μ/k
/// of their normal forces: no state is more central in both at once.
struct CentralState {
  double margin = 0;                           ///< the central margin k
  std::vector<InterfaceResultant> resultants;  ///< the state, one resultant per interface
};

/// The most central state of blocks that stand under self-weight, given their
/// geometric_safety_factor() (an upper bound of the central margin).
CentralState central_state(const EquilibriumModel& model, const EquilibriumOptions& options,
                           double safety_factor);

/// What an interface would need beyond compression within the friction cone.
struct InterfaceFailure {
  int interface = -1;          ///< its index in EquilibriumModel::interfaces
  double tension = 0;          ///< N, pulling its blocks together
  double friction_excess = 0;  ///< N, tangential force beyond μ times the normal force
};

/// Where blocks that do not stand fail: the least-infeasible state.
struct Failure {
  /// The interfaces that need tension or friction beyond μ, most first (ties by index).
  std::vector<InterfaceFailure> interfaces;
  /// The tension and the friction excess in all, N.
  ///@{
  double tension = 0, friction_excess = 0;
  ///@}
  /// Blocks that no interface can hold (joined to nothing that stands), on falsework.
  Falsework falsework;
};

/// The least-infeasible state: equilibrium with, at every interface point, tension and
/// tangential force without normal force allowed at a cost of 1 per unit of force (and
/// falsework at 1000 per unit of wrench), their sum minimised; the LP's vertex, so the
/// interfaces that need them are few.
Failure least_infeasible(const EquilibriumModel& model, const EquilibriumOptions& options);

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
