// The local/global solver: exact on a linear problem, energy never increases (random inputs),
// the factorisation is reused until the weights change, clear errors.
#include "voussoir/solver/local_global.h"

#include <gtest/gtest.h>

#include <random>

#include "voussoir/solver/constraints.h"

namespace voussoir::solver {
namespace {

// Random points, with closeness to random targets and edge lengths, planarity of random quads,
// hinge angles and a Laplacian: a non-convex problem.
struct RandomProblem {
  Points x;
  LocalGlobalSolver solver;
  explicit RandomProblem(unsigned seed, int n = 40) : x(n, 3), solver(n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < n; ++i) x.row(i) << u(rng), u(rng), u(rng);
    std::vector<DistanceConstraints::Pair> pairs;
    std::vector<double> lengths;
    std::vector<std::vector<int>> loops, neighbours;
    std::vector<HingeAngleConstraints::Hinge> hinges;
    std::vector<double> angles;
    std::vector<int> points;
    for (int i = 0; i < n; ++i) {
      pairs.push_back({i, (i + 1) % n});
      lengths.push_back(0.2 + 0.3 * (u(rng) + 1));
      if (i + 3 < n) loops.push_back({i, i + 1, i + 2, i + 3});
      if (i + 3 < n)
        hinges.push_back({i, i + 1, {i + 2}, {i + 3}}), angles.push_back(90 + 80 * (u(rng) + 1));
      points.push_back(i);
      neighbours.push_back({(i + 1) % n, (i + n - 1) % n});
    }
    solver.add_group(std::make_shared<DistanceConstraints>("edge", pairs, lengths), 1);
    solver.add_group(std::make_shared<PlanarityConstraints>(loops), 2);
    solver.add_group(std::make_shared<HingeAngleConstraints>(hinges, angles), 0.5);
    solver.add_group(std::make_shared<LaplacianConstraints>(points, neighbours), 0.1);
    // Closeness to the plane z = 0 (a fixed target set; its nearest point is exact).
    solver.add_group(
        std::make_shared<ClosenessConstraints>(
            points, std::vector<int>(n, 0),
            std::vector<ClosenessConstraints::ClosestPoint>{[](int, const Eigen::RowVector3d& q) {
              return Eigen::RowVector3d(q[0], q[1], 0);
            }}),
        0.3);
  }
};

TEST(LocalGlobalSolver, EnergyNeverIncreasesOnRandomProblems) {
  for (unsigned seed = 1; seed <= 25; ++seed) {
    for (int history : {0, 5}) {
      RandomProblem pb(seed);
      SolveOptions o;
      o.max_iterations = 300;
      o.relative_tolerance = 0;
      o.anderson_history = history;
      const SolveReport r = pb.solver.solve(pb.x, o);
      ASSERT_EQ(static_cast<int>(r.energy.size()), r.iterations + 1);
      for (std::size_t k = 1; k < r.energy.size(); ++k)
        ASSERT_LE(r.energy[k], r.energy[k - 1])
            << "seed " << seed << " history " << history << " iteration " << k;
      EXPECT_LT(r.energy.back(), r.energy.front()) << seed;
      double sum = 0;
      for (double e : r.group_energy) sum += e;
      EXPECT_NEAR(sum, r.energy.back(), 1e-12 * (1 + r.energy.back()));
    }
  }
}

// The stop hook ends a solve after the iteration at which it first says so; until then the
// iterates are those of the same solve without it.
TEST(LocalGlobalSolver, StopHookEndsTheSolveUnderWay) {
  RandomProblem stopped(4), full(4);
  SolveOptions o;
  o.max_iterations = 100;
  o.relative_tolerance = 0;
  const SolveReport r_full = full.solver.solve(full.x, o);
  int calls = 0;
  o.stop = [&calls] { return ++calls == 7; };
  const SolveReport r = stopped.solver.solve(stopped.x, o);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_FALSE(r.converged);
  ASSERT_GT(r_full.energy.size(), r.energy.size());
  for (std::size_t k = 0; k < r.energy.size(); ++k) EXPECT_EQ(r.energy[k], r_full.energy[k]);
}

TEST(LocalGlobalSolver, AndersonAccelerationReachesTheSameEnergyFaster) {
  int faster = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    RandomProblem plain(seed), accelerated(seed);
    SolveOptions o;
    o.max_iterations = 2000;
    o.relative_tolerance = 1e-9;
    o.anderson_history = 0;
    const SolveReport a = plain.solver.solve(plain.x, o);
    o.anderson_history = 5;
    const SolveReport b = accelerated.solver.solve(accelerated.x, o);
    faster += b.iterations < a.iterations;
    EXPECT_GT(b.accelerated_steps, 0);
  }
  EXPECT_GE(faster, 8);
}

TEST(LocalGlobalSolver, SolvesAConvexQuadraticProblemExactly) {
  // Closeness of point 0 to (1, 2, 3) and of point 1 to (3, 2, 1), plus a spring of rest
  // length 0 between them (a Distance target 0 is the zero vector): the minimiser of
  // |x0 - a|^2 + |x1 - b|^2 + |x1 - x0|^2 is x0 = (2a + b)/3, x1 = (a + 2b)/3.
  LocalGlobalSolver solver(2);
  const Eigen::RowVector3d a(1, 2, 3), b(3, 2, 1);
  std::vector<ClosenessConstraints::ClosestPoint> sets = {
      [a](int, const Eigen::RowVector3d&) { return a; },
      [b](int, const Eigen::RowVector3d&) { return b; }};
  solver.add_group(
      std::make_shared<ClosenessConstraints>(std::vector<int>{0, 1}, std::vector<int>{0, 1}, sets),
      1);
  solver.add_group(
      std::make_shared<DistanceConstraints>(
          "spring", std::vector<DistanceConstraints::Pair>{{0, 1}}, std::vector<double>{0}),
      1);
  Points x = Points::Zero(2, 3);
  x(1, 0) = 1e-3;  // any non-degenerate start
  const SolveReport r = solver.solve(x);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR((x.row(0) - (2 * a + b) / 3).norm(), 0, 1e-12);
  EXPECT_NEAR((x.row(1) - (a + 2 * b) / 3).norm(), 0, 1e-12);
  EXPECT_NEAR(r.energy.back(), 2.0 * 8 / 9 + 8.0 / 9 * 0 + (x.row(1) - x.row(0)).squaredNorm(),
              1e-12);
}

TEST(LocalGlobalSolver, ReusesTheFactorisationUntilWeightsChange) {
  RandomProblem pb(7);
  EXPECT_EQ(pb.solver.solve(pb.x).factorizations, 1);
  EXPECT_EQ(pb.solver.solve(pb.x).factorizations, 0);  // targets only: reused
  pb.solver.set_lambda(0, 3);
  EXPECT_EQ(pb.solver.solve(pb.x).factorizations, 1);
  EXPECT_EQ(pb.solver.solve(pb.x).factorizations, 0);
}

TEST(LocalGlobalSolver, RejectsBadInput) {
  EXPECT_THROW(LocalGlobalSolver(0), std::invalid_argument);
  LocalGlobalSolver solver(3);
  EXPECT_THROW(solver.add_group(nullptr, 1), std::invalid_argument);
  // Only point 0 and 1 are constrained: the system is singular.
  solver.add_group(
      std::make_shared<DistanceConstraints>("edge", std::vector<DistanceConstraints::Pair>{{0, 1}},
                                            std::vector<double>{1}),
      1);
  Points x = Points::Random(3, 3);
  EXPECT_THROW(solver.solve(x), std::runtime_error);
  Points wrong = Points::Random(2, 3);
  EXPECT_THROW(solver.solve(wrong), std::invalid_argument);
  EXPECT_THROW(
      solver.add_group(
          std::make_shared<PlanarityConstraints>(std::vector<std::vector<int>>{{0, 1, 2}}), -1),
      std::invalid_argument);
}

}  // namespace
}  // namespace voussoir::solver
