// Optimal 1-D k-means: brute force over contiguous partitions of sorted values (n <= 10) and
// over all set partitions (n <= 8, confirming that contiguous ones suffice), on seeded random
// inputs with duplicates and exact ties; structural checks of every result; k beyond the
// number of distinct values; k = 1; separated clusters; order independence and tie-breaking;
// inputs of 50 to 1 500 values and 8 000 values against an independent quadratic reference
// DP; invalid input.
#include "voussoir/cluster/kmeans1d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace voussoir {
namespace {

constexpr double kRel = 1e-12;

/// Sum of squared deviations of a labelling with `blocks` clusters, accurately: long double,
/// each cluster shifted by its first member, corrected two-pass formula.
long double partition_energy(std::span<const double> v, std::span<const int> label, int blocks) {
  const auto b = static_cast<std::size_t>(blocks);
  std::vector<long double> base(b, 0), sum(b, 0), dev(b, 0), sq(b, 0);
  std::vector<long double> count(b, 0);
  std::vector<bool> seen(b, false);
  for (std::size_t t = 0; t < v.size(); ++t) {
    const auto c = static_cast<std::size_t>(label[t]);
    if (!seen[c]) base[c] = v[t], seen[c] = true;
    sum[c] += v[t] - base[c];
    count[c] += 1;
  }
  std::vector<long double> mean(b, 0);
  for (std::size_t c = 0; c < b; ++c)
    if (count[c] > 0) mean[c] = base[c] + sum[c] / count[c];
  for (std::size_t t = 0; t < v.size(); ++t) {
    const auto c = static_cast<std::size_t>(label[t]);
    const long double e = v[t] - mean[c];
    dev[c] += e;
    sq[c] += e * e;
  }
  long double energy = 0;
  for (std::size_t c = 0; c < b; ++c)
    if (count[c] > 0) energy += std::max(0.0L, sq[c] - dev[c] * dev[c] / count[c]);
  return energy;
}

/// |a - b| <= rel * max(|a|, |b|) (so zero only matches zero).
::testing::AssertionResult rel_near(long double a, long double b, double rel = kRel) {
  const long double d = std::fabs(a - b);
  if (d <= rel * std::max(std::fabs(a), std::fabs(b))) return ::testing::AssertionSuccess();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.17Lg vs %.17Lg (relative difference %.3Lg)", a, b,
                d / std::max(std::fabs(a), std::fabs(b)));
  return ::testing::AssertionFailure() << buf;
}

std::size_t distinct_count(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return static_cast<std::size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

/// Every documented property of r = kmeans1d(v, k) except optimality.
void check_structure(const std::vector<double>& v, int k, const Partition1D& r) {
  const std::size_t n = v.size();
  const std::size_t K = std::min(static_cast<std::size_t>(k), distinct_count(v));
  ASSERT_EQ(r.label.size(), n);
  ASSERT_EQ(r.centroid.size(), K);
  ASSERT_EQ(r.size.size(), K);
  std::vector<int> count(K, 0);
  for (int l : r.label) {
    ASSERT_GE(l, 0);
    ASSERT_LT(static_cast<std::size_t>(l), K);
    ++count[static_cast<std::size_t>(l)];
  }
  EXPECT_EQ(count, r.size);
  EXPECT_EQ(std::accumulate(r.size.begin(), r.size.end(), std::size_t{0}), n);
  for (int s : r.size) EXPECT_GT(s, 0);
  for (std::size_t c = 1; c < K; ++c) EXPECT_LT(r.centroid[c - 1], r.centroid[c]);

  // Centroids are the cluster means.
  std::vector<long double> sum(K, 0);
  const double lo = *std::min_element(v.begin(), v.end());
  const double hi = *std::max_element(v.begin(), v.end());
  for (std::size_t t = 0; t < n; ++t) sum[static_cast<std::size_t>(r.label[t])] += v[t];
  for (std::size_t c = 0; c < K; ++c) {
    const long double mean = sum[c] / r.size[c];
    EXPECT_LE(std::fabs(r.centroid[c] - mean), 1e-14L * std::max(std::fabs(lo), std::fabs(hi)))
        << "cluster " << c;
  }

  // Clusters are ordered runs of the sorted values: equal values share a label, labels never
  // decrease along the sorted values, and each value is nearest its own centroid.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  for (std::size_t p = 1; p < n; ++p) {
    const std::size_t a = order[p - 1], b = order[p];
    EXPECT_LE(r.label[a], r.label[b]);
    if (v[a] == v[b]) {
      EXPECT_EQ(r.label[a], r.label[b]);
    }
  }
  const double slack = 1e-12 * (hi - lo);
  for (std::size_t t = 0; t < n; ++t) {
    const double own = std::fabs(v[t] - r.centroid[static_cast<std::size_t>(r.label[t])]);
    for (std::size_t c = 0; c < K; ++c)
      EXPECT_LE(own, std::fabs(v[t] - r.centroid[c]) + slack) << "value " << v[t];
  }

  // The energy is that of the returned labels.
  EXPECT_TRUE(rel_near(r.energy, partition_energy(v, r.label, static_cast<int>(K)), 1e-15))
      << "energy of the labels";
}

/// best[b] = minimal energy over partitions of sorted v into exactly b contiguous runs.
std::vector<long double> contiguous_optima(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  std::vector<long double> best(n + 1, std::numeric_limits<long double>::infinity());
  std::vector<int> label(n);
  for (std::uint32_t cuts = 0; cuts < (1u << (n - 1)); ++cuts) {
    int c = 0;
    for (std::size_t t = 0; t < n; ++t) {
      if (t > 0 && (cuts >> (t - 1) & 1u)) ++c;
      label[t] = c;
    }
    auto& b = best[static_cast<std::size_t>(c) + 1];
    b = std::min(b, partition_energy(v, label, c + 1));
  }
  return best;
}

/// best[b] = minimal energy over all set partitions of v into exactly b blocks (restricted
/// growth strings); `partitions` counts them.
std::vector<long double> set_partition_optima(const std::vector<double>& v,
                                              std::size_t& partitions) {
  const std::size_t n = v.size();
  std::vector<long double> best(n + 1, std::numeric_limits<long double>::infinity());
  std::vector<int> label(n, 0), max_prefix(n, 0);  // max_prefix[t] = max(label[0..t])
  partitions = 0;
  while (true) {
    ++partitions;
    const int blocks = max_prefix[n - 1] + 1;
    auto& b = best[static_cast<std::size_t>(blocks)];
    b = std::min(b, partition_energy(v, label, blocks));
    // Next restricted growth string: label[t] <= max(label[0..t-1]) + 1.
    std::size_t t = n - 1;
    while (t > 0 && label[t] == max_prefix[t - 1] + 1) --t;
    if (t == 0) break;
    ++label[t];
    max_prefix[t] = std::max(max_prefix[t - 1], label[t]);
    for (std::size_t u = t + 1; u < n; ++u) label[u] = 0, max_prefix[u] = max_prefix[t];
  }
  return best;
}

long double best_at_most(const std::vector<long double>& best, int k) {
  long double e = std::numeric_limits<long double>::infinity();
  for (std::size_t b = 1; b < best.size() && b <= static_cast<std::size_t>(k); ++b)
    e = std::min(e, best[b]);
  return e;
}

constexpr int kKinds = 8;

/// Random input of kind 0..kKinds-1, many with duplicates and exact ties.
std::vector<double> random_values(std::mt19937_64& rng, std::size_t n, int kind) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> pool;
  for (int p = 0; p < 3; ++p) pool.push_back(u(rng) * 10 - 5);
  std::vector<double> v(n);
  for (auto& x : v) {
    switch (kind) {
      case 0:
        x = u(rng);
        break;  // continuous
      case 1:
        x = static_cast<double>(rng() % 4);
        break;  // integers 0..3
      case 2:
        x = 0.05 + 0.001 * static_cast<double>(rng() % 7);
        break;  // edge lengths, grid
      case 3:
        x = 180 + 1e-6 * g(rng);
        break;  // angles, tiny spread
      case 4:
        x = pool[rng() % pool.size()];
        break;  // 3 values repeated
      case 5:
        x = 0.1 * static_cast<double>(static_cast<int>(rng() % 7) - 3);
        break;  // ±0.1 grid
      case 6:
        x = 170 + 10 * u(rng);
        break;  // angles, wide spread
      default:
        x = 60 + 30 * static_cast<double>(rng() % 5) + 1e-3 * g(rng);  // far groups
    }
  }
  return v;
}

TEST(KMeans1D, MatchesBruteForceOverContiguousPartitions) {
  std::mt19937_64 rng(20240611);
  int cases = 0;
  for (std::size_t n = 1; n <= 10; ++n)
    for (int rep = 0; rep < 70; ++rep) {
      const int kind = rep % kKinds;
      std::vector<double> v = random_values(rng, n, kind);
      const std::vector<long double> best = contiguous_optima(v);
      for (int k = 1; k <= static_cast<int>(n) + 2; ++k) {
        SCOPED_TRACE("n = " + std::to_string(n) + ", kind = " + std::to_string(kind) +
                     ", rep = " + std::to_string(rep) + ", k = " + std::to_string(k));
        const Partition1D r = kmeans1d(v, k);
        check_structure(v, k, r);
        EXPECT_TRUE(rel_near(r.energy, best_at_most(best, k)));
        ++cases;
      }
    }
  EXPECT_GT(cases, 5000);
}

TEST(KMeans1D, ContiguousPartitionsAreOptimalAmongAllSetPartitions) {
  std::mt19937_64 rng(7);
  for (std::size_t n = 1; n <= 8; ++n)
    for (int rep = 0; rep < 21; ++rep) {
      const int kind = rep % kKinds;
      std::vector<double> v = random_values(rng, n, kind);
      std::size_t partitions = 0;
      const std::vector<long double> any = set_partition_optima(v, partitions);
      constexpr std::size_t kBell[] = {1, 1, 2, 5, 15, 52, 203, 877, 4140};
      ASSERT_EQ(partitions, kBell[n]);
      const std::vector<long double> contiguous = contiguous_optima(v);
      for (int k = 1; k <= static_cast<int>(n) + 1; ++k) {
        SCOPED_TRACE("n = " + std::to_string(n) + ", kind = " + std::to_string(kind) +
                     ", rep = " + std::to_string(rep) + ", k = " + std::to_string(k));
        const long double e = best_at_most(any, k);
        EXPECT_TRUE(rel_near(best_at_most(contiguous, k), e));
        EXPECT_TRUE(rel_near(kmeans1d(v, k).energy, e));
      }
    }
}

TEST(KMeans1D, KLargerThanDistinctCount) {
  const std::vector<double> v = {2, 1, 2, 3, 1, 3, 3};
  for (int k = 3; k <= 10; ++k) {
    const Partition1D r = kmeans1d(v, k);
    check_structure(v, k, r);
    EXPECT_EQ(r.centroid, (std::vector<double>{1, 2, 3}));
    EXPECT_EQ(r.size, (std::vector<int>{2, 2, 3}));
    EXPECT_EQ(r.label, (std::vector<int>{1, 0, 1, 2, 0, 2, 2}));
    EXPECT_EQ(r.energy, 0.0);
  }
  // Equal values whose mean is not exactly computable by naive summation.
  const std::vector<double> same(5000, 0.1);
  const Partition1D r = kmeans1d(same, 4);
  EXPECT_EQ(r.centroid, (std::vector<double>{0.1}));
  EXPECT_EQ(r.size, (std::vector<int>{5000}));
  EXPECT_EQ(r.energy, 0.0);
  const Partition1D one = kmeans1d(std::vector<double>{-3.5}, 50);
  EXPECT_EQ(one.label, (std::vector<int>{0}));
  EXPECT_EQ(one.centroid, (std::vector<double>{-3.5}));
  EXPECT_EQ(one.energy, 0.0);
}

TEST(KMeans1D, OneClusterEnergyIsNTimesVariance) {
  std::mt19937_64 rng(11);
  for (int kind = 0; kind < kKinds; ++kind)
    for (std::size_t n : {1u, 2u, 17u, 1000u}) {
      SCOPED_TRACE("kind = " + std::to_string(kind) + ", n = " + std::to_string(n));
      const std::vector<double> v = random_values(rng, n, kind);
      const Partition1D r = kmeans1d(v, 1);
      check_structure(v, 1, r);
      EXPECT_EQ(r.label, std::vector<int>(n, 0));
      // n * population variance, two-pass in long double.
      long double mean = 0;
      for (double x : v) mean += x;
      mean /= static_cast<long double>(n);
      long double ss = 0, dev = 0;
      for (double x : v) ss += (x - mean) * (x - mean), dev += x - mean;
      const long double variance = (ss - dev * dev / static_cast<long double>(n)) / n;
      if (distinct_count(v) == 1) {
        EXPECT_EQ(r.energy, 0.0);
      } else {
        EXPECT_TRUE(rel_near(r.energy, static_cast<long double>(n) * variance));
      }
    }
}

TEST(KMeans1D, SeparatedClustersAreFoundExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int rep = 0; rep < 40; ++rep) {
    const int k = 1 + rep % 12;
    const double scale = rep % 2 == 0 ? 0.05 : 180;  // edge lengths or angles
    std::vector<double> v;
    std::vector<int> truth;
    std::vector<int> size(static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c) {
      size[static_cast<std::size_t>(c)] = 1 + static_cast<int>(rng() % 30);
      for (int t = 0; t < size[static_cast<std::size_t>(c)]; ++t) {
        v.push_back(scale * (1 + 0.1 * c + 0.001 * u(rng)));  // gaps 100x the spread
        truth.push_back(c);
      }
    }
    // Shuffle values and labels together.
    std::vector<std::size_t> perm(v.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<double> pv;
    std::vector<int> pt;
    for (std::size_t p : perm) pv.push_back(v[p]), pt.push_back(truth[p]);
    SCOPED_TRACE("rep = " + std::to_string(rep) + ", k = " + std::to_string(k));
    const Partition1D r = kmeans1d(pv, k);
    check_structure(pv, k, r);
    EXPECT_EQ(r.label, pt);
    EXPECT_EQ(r.size, size);
  }
}

TEST(KMeans1D, TiesAreBrokenDeterministically) {
  // {0}|{1,2} and {0,1}|{2} are equally good: the last cluster starts as early as possible.
  Partition1D r = kmeans1d(std::vector<double>{2, 0, 1}, 2);
  EXPECT_EQ(r.label, (std::vector<int>{1, 0, 1}));
  EXPECT_EQ(r.energy, 0.5);
  // Four equally spaced values into 3 clusters: {0}|{1}|{2,3}.
  r = kmeans1d(std::vector<double>{0, 1, 2, 3}, 3);
  EXPECT_EQ(r.label, (std::vector<int>{0, 1, 2, 2}));
  EXPECT_EQ(r.energy, 0.5);
  // Symmetric duplicates: {0,0}|{1,1,2,2} against {0,0,1,1}|{2,2}.
  r = kmeans1d(std::vector<double>{0, 1, 2, 0, 1, 2}, 2);
  EXPECT_EQ(r.label, (std::vector<int>{0, 1, 1, 0, 1, 1}));
  EXPECT_EQ(r.energy, 1.0);
}

TEST(KMeans1D, ResultDependsOnlyOnTheMultisetOfValues) {
  std::mt19937_64 rng(5);
  for (int rep = 0; rep < 60; ++rep) {
    const int kind = rep % kKinds;
    const std::vector<double> v = random_values(rng, 1 + rng() % 300, kind);
    const int k = 1 + static_cast<int>(rng() % 12);
    SCOPED_TRACE("rep = " + std::to_string(rep) + ", k = " + std::to_string(k));
    const Partition1D r = kmeans1d(v, k);
    check_structure(v, k, r);
    const Partition1D again = kmeans1d(v, k);
    EXPECT_EQ(again.label, r.label);
    EXPECT_EQ(again.energy, r.energy);
    std::vector<std::size_t> perm(v.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<double> pv;
    std::vector<int> pl;
    for (std::size_t p : perm) pv.push_back(v[p]), pl.push_back(r.label[p]);
    const Partition1D s = kmeans1d(pv, k);
    EXPECT_EQ(s.label, pl);
    EXPECT_EQ(s.size, r.size);
    EXPECT_EQ(s.centroid, r.centroid);  // bitwise
    EXPECT_EQ(s.energy, r.energy);
  }
}

/// Straightforward O(k n^2) DP on the sorted values, written independently of the library: no
/// prefix sums (each candidate last cluster [i..j] is accumulated directly, in long double, as
/// i decreases) and no monotonicity of optimal splits. The only shortcut is exact: the scan
/// over i stops once the cost of [i..j] alone exceeds the best value found (costs only grow as
/// i decreases, and earlier layers are >= 0). The j of a layer are shared by two threads.
/// Returns the optimal labels of sorted v into at most k clusters, ties going to the smallest
/// start of the last cluster, then of the one before it, and so on.
std::vector<int> reference_dp(const std::vector<double>& sorted, int k) {
  const std::size_t n = sorted.size();
  const std::size_t K = std::min(static_cast<std::size_t>(k), n);
  const long double shift = sorted[n / 2];
  std::vector<long double> y(n);
  for (std::size_t t = 0; t < n; ++t) y[t] = sorted[t] - shift;
  auto ssq = [](long double s1, long double s2, std::size_t count) {
    return std::max(0.0L, s2 - s1 * s1 / static_cast<long double>(count));
  };
  std::vector<long double> prev(n), cur(n);
  long double s1 = 0, s2 = 0;
  for (std::size_t j = 0; j < n; ++j) {
    s1 += y[j];
    s2 += y[j] * y[j];
    prev[j] = ssq(s1, s2, j + 1);
  }
  std::vector<std::vector<std::uint32_t>> start(K, std::vector<std::uint32_t>(n, 0));
  for (std::size_t c = 1; c < K; ++c) {
    auto layer = [&](std::size_t j_begin, std::size_t j_end) {
      for (std::size_t j = j_begin; j < j_end; ++j) {
        long double best = std::numeric_limits<long double>::infinity();
        std::size_t arg = j;
        long double a1 = 0, a2 = 0;  // sums over [i..j]
        for (std::size_t i = j + 1; i-- > c;) {
          a1 += y[i];
          a2 += y[i] * y[i];
          const long double w = ssq(a1, a2, j + 1 - i);
          if (w > best) break;
          const long double e = prev[i - 1] + w;
          if (e <= best) best = e, arg = i;  // <=: the smallest optimal start wins ties
        }
        cur[j] = best;
        start[c][j] = static_cast<std::uint32_t>(arg);
      }
    };
    // Work per j grows with j: split so that both halves do about the same.
    const std::size_t split =
        std::max(c, static_cast<std::size_t>(static_cast<double>(n) / std::sqrt(2.0)));
    std::thread other(layer, split, n);
    layer(c, split);
    other.join();
    std::swap(prev, cur);
  }
  std::vector<int> label(n);
  std::size_t j = n - 1;
  for (std::size_t c = K; c-- > 0;) {
    const std::size_t i = c == 0 ? 0 : start[c][j];
    for (std::size_t t = i; t <= j; ++t) label[t] = static_cast<int>(c);
    if (c > 0) j = i - 1;
  }
  return label;
}

TEST(KMeans1D, MediumInputsMatchQuadraticReferenceDP) {
  std::mt19937_64 rng(99);
  for (std::size_t n : {50u, 400u, 1500u})
    for (int kind = 0; kind < kKinds; ++kind) {
      const std::vector<double> v = random_values(rng, n, kind);
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      for (int k : {2, 3, 7, 20, 50}) {
        SCOPED_TRACE("n = " + std::to_string(n) + ", kind = " + std::to_string(kind) +
                     ", k = " + std::to_string(k));
        const Partition1D r = kmeans1d(v, k);
        check_structure(v, k, r);
        const std::vector<int> ref = reference_dp(sorted, k);
        EXPECT_TRUE(rel_near(r.energy, partition_energy(sorted, ref, k)));
      }
    }
}

TEST(KMeans1D, LargeInputMatchesQuadraticReferenceDP) {
  // 8 000 values keep the quadratic reference under a second (40 000 took 17 s, the
  // optimised DP 0.05 s).
  std::mt19937_64 rng(40000);
  std::vector<double> v(8000);
  // A mixture of edge-length-like groups of different spreads, plus uniform background.
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.02, 0.08);
  for (std::size_t t = 0; t < v.size(); ++t)
    v[t] = t % 4 == 0 ? u(rng) : 0.03 + 0.005 * static_cast<double>(t % 9) + 0.0004 * g(rng);
  const int k = 20;

  const auto t0 = std::chrono::steady_clock::now();
  const Partition1D r = kmeans1d(v, k);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing   ] kmeans1d: %zu values, k = %d: %.4f s\n", v.size(), k, seconds);
  RecordProperty("kmeans1d_seconds", std::to_string(seconds));
  check_structure(v, k, r);

  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<int> ref = reference_dp(sorted, k);
  std::printf("[ timing   ] reference DP: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  const long double ref_energy = partition_energy(sorted, ref, k);
  EXPECT_TRUE(rel_near(r.energy, ref_energy));
  // Same partition: the clusters start at the same sorted positions (the values are distinct).
  ASSERT_EQ(distinct_count(v), v.size());
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<std::size_t> starts, ref_starts;
  for (std::size_t p = 1; p < v.size(); ++p) {
    if (r.label[order[p]] != r.label[order[p - 1]]) starts.push_back(p);
    if (ref[p] != ref[p - 1]) ref_starts.push_back(p);
  }
  EXPECT_EQ(starts.size(), static_cast<std::size_t>(k - 1));
  EXPECT_EQ(starts, ref_starts);
}

TEST(KMeans1D, InvalidInputThrows) {
  const std::vector<double> ok = {1, 2, 3};
  EXPECT_THROW(kmeans1d(ok, 0), std::invalid_argument);
  EXPECT_THROW(kmeans1d(ok, -4), std::invalid_argument);
  EXPECT_THROW(kmeans1d(std::vector<double>{}, 3), std::invalid_argument);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    const std::vector<double> v = {1, bad, 3};
    EXPECT_THROW(kmeans1d(v, 2), std::invalid_argument);
  }
  // The messages say what is wrong.
  auto message = [](std::span<const double> v, int k) {
    try {
      kmeans1d(v, k);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message(ok, 0).find("at least 1"), std::string::npos) << message(ok, 0);
  EXPECT_NE(message({}, 2).find("no values"), std::string::npos) << message({}, 2);
  const std::vector<double> nan = {1, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_NE(message(nan, 2).find("not finite"), std::string::npos) << message(nan, 2);
}

}  // namespace
}  // namespace voussoir
