// TilingSource: each source gives the tiling its own function gives, dispatched once, and no
// source (or an empty one) is a clear error.
#include "voussoir/remesh/tiling_source.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "fixtures.h"
#include "voussoir/io/input_error.h"

namespace voussoir {
namespace {

using testing::same_mesh;

TEST(TilingSource, EachSourceGivesItsTiling) {
  // An Archimedean tiling is generated reach + 4 wide.
  EXPECT_TRUE(same_mesh(tiling_covering(NamedTiling{"3^2.4.3.4"}, 6.5),
                        archimedean_tiling("3^2.4.3.4", 10.5, 10.5)));
  // A given tiling is used as it is.
  const PolyMesh grid = testing::rect_grid(2, 3);
  EXPECT_TRUE(same_mesh(tiling_covering(GivenTiling{grid}, 100), grid));
  // A cell is centred and repeated over the square, by its bounding box or by the periods.
  const PolyMesh centred = centred_tiling(grid);
  EXPECT_TRUE(same_mesh(tiling_covering(RepeatedCell{grid, std::nullopt}, 10),
                        repeat_tiling(centred, *rectangular_periods(grid), {-5, 5, -5, 5}, "c")));
  const TilingPeriods skewed{{2, 3}, {2, 0}};
  EXPECT_TRUE(same_mesh(tiling_covering(RepeatedCell{grid, skewed}, 8),
                        repeat_tiling(centred, skewed, {-4, 4, -4, 4}, "c")));
}

TEST(TilingSource, NoTilingOrANonPeriodicCellIsAClearError) {
  EXPECT_FALSE(has_tiling(TilingSource{}));
  EXPECT_FALSE(has_tiling(NamedTiling{""}));
  EXPECT_FALSE(has_tiling(GivenTiling{}));
  EXPECT_TRUE(has_tiling(NamedTiling{"4^4"}));
  EXPECT_THROW(tiling_covering(TilingSource{}, 5), std::invalid_argument);
  EXPECT_THROW(tiling_covering(GivenTiling{}, 5), std::invalid_argument);
  PolyMesh l;  // an L tromino: no rectangular periods
  l.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                {1, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}};
  l.faces = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}};
  try {
    tiling_covering(RepeatedCell{l, std::nullopt}, 6);
    ADD_FAILURE() << "a cell that is not periodic by its bounding box was repeated";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--repeat"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("give its two translations"), std::string::npos);
  }
}

}  // namespace
}  // namespace voussoir
