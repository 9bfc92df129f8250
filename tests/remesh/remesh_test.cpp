// The remesh stage on its own: a surface prepared once gives, for any placement, the base mesh
// a fresh preparation gives (the studio's preview re-maps on a cached parameterization), and
// run_pipeline's remesh is that stage.
#include "voussoir/remesh/remesh.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "fixtures.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir {
namespace {

using testing::same_mesh;

TEST(Remesh, APreparedSurfaceServesEveryPlacement) {
  const PolyMesh dome = dome_surface(10, 60, 12);
  const PreparedSurface once = prepare_surface(dome);
  const TilingPlacement a{1.2, 0, {0, 0}}, b{2.0, 17, {0.3, -0.4}};
  const PlacedTiling first = place_tiling(once, NamedTiling{"4^4"}, a);
  const PlacedTiling second = place_tiling(once, NamedTiling{"3^6"}, b);
  const PlacedTiling again = place_tiling(once, NamedTiling{"4^4"}, a);
  EXPECT_TRUE(same_mesh(first.mapped.mesh, again.mapped.mesh));
  const PlacedTiling fresh = place_tiling(prepare_surface(dome), NamedTiling{"3^6"}, b);
  EXPECT_TRUE(same_mesh(second.mapped.mesh, fresh.mapped.mesh));
  EXPECT_TRUE(same_mesh(second.tiling_placed, fresh.tiling_placed));
  EXPECT_GT(first.mapped.kept, 0);
  EXPECT_NE(first.mapped.kept, second.mapped.kept);
  EXPECT_THROW(place_tiling(once, NamedTiling{"4^4"}, {0, 0, {0, 0}}), std::invalid_argument);
  EXPECT_THROW(place_tiling(once, TilingSource{}, a), std::invalid_argument);
}

TEST(Remesh, RunPipelineRemeshesAsTheStageDoes) {
  RunOptions o;
  o.surface = dome_surface(10, 60, 12);
  o.tiling = NamedTiling{"4^4"};
  o.placement = {1.5, 10, {0.2, 0}};
  o.thickness = 0.5;
  o.edge_clusters = o.dihedral_clusters = 1;
  o.optimize_mesh = false;
  o.merge_clusters = false;
  o.analyze = false;
  const RunResult r = run_pipeline(o);
  const PlacedTiling p = place_tiling(prepare_surface(o.surface), o.tiling, o.placement);
  ASSERT_TRUE(r.remeshed);
  EXPECT_TRUE(same_mesh(r.remeshed->mesh, p.mapped.mesh));
  EXPECT_TRUE(same_mesh(r.tiling_placed, p.tiling_placed));
}

}  // namespace
}  // namespace voussoir
