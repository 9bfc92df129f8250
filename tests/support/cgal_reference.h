// CGAL's exact kernel as the reference that tests and benchmarks check voussoir against:
// the types, conversions and exact volumes both need.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>

#include <sstream>
#include <type_traits>
#include <utility>

#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir::support::cgal {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using KPoint = K::Point_3;
using KPlane = K::Plane_3;
using Polyhedron = CGAL::Polyhedron_3<K>;
using Nef = CGAL::Nef_polyhedron_3<K>;
using KMesh = CGAL::Surface_mesh<KPoint>;
/// The exact number type behind K::FT (mpq_class or CGAL::Gmpq, by configuration).
using ExactFT = std::decay_t<decltype(CGAL::exact(std::declval<K::FT>()))>;

/// A double point as an exact one.
inline KPoint to_point(Vec3 v) { return {v.x, v.y, v.z}; }

/// CGAL's exact field type as a canonical voussoir::Rational.
template <class T>
Rational to_rational(const T& x) {
  Rational r;
  if constexpr (std::is_same_v<T, Rational>) {
    r = x;
  } else {
    std::ostringstream s;
    s << x;  // "n/d" or "n"
    r = Rational(s.str());
  }
  r.canonicalize();
  return r;
}

/// Exact volume of a closed, outward-oriented polygon mesh: a fan of signed tetrahedra per
/// face from one apex.
ExactFT mesh_volume(const KMesh& m);

/// Dimension of a Nef polyhedron (-1 empty ... 3 solid). number_of_volumes() counts the
/// unbounded outer volume, so a solid has at least two; a flat polygon has facets but a single
/// volume; and so on.
int nef_dimension(const Nef& n);

/// Exact volume of a Nef polyhedron (0 unless it is a solid).
ExactFT nef_volume(const Nef& n);

}  // namespace voussoir::support::cgal
