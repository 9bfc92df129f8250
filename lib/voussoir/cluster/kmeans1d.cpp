// Optimal one-dimensional k-means by dynamic programming.
//
// Written by hand because no Debian-packaged library offers exact 1-D k-means (the reference
// implementation, Ckmeans.1d.dp, is a CRAN package for R, not in Debian). The algorithm is the
// classical DP over the sorted distinct values (with multiplicities),
//   D[c][j] = min_{c <= i <= j} D[c-1][i-1] + cost(i, j),
// where cost(i, j) is the within-cluster sum of squares of sorted[i..j] (H. Wang & M. Song,
// "Ckmeans.1d.dp: optimal k-means clustering in one dimension by dynamic programming", The R
// Journal 3(2), 2011). cost satisfies the quadrangle inequality, so the smallest optimal start
// of the last cluster is nondecreasing in j, and each layer is filled by divide and conquer in
// O(n log n) (A. Grønlund et al., "Fast exact k-means, k-medians and Bregman divergence
// clustering in 1D", 2017): O(k n log n) overall for n distinct values. As in Ckmeans.1d.dp,
// that start is also bounded below by the one of the previous layer (c - 1).
#include "voussoir/cluster/kmeans1d.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace voussoir {

namespace {

/// The DP over the distinct sorted values 0..m-1 with multiplicities. Prefix sums of the values
/// shifted by a reference (to limit cancellation) are kept in long double, and every decision
/// is the one long double arithmetic makes. For speed, candidates are first screened in double:
/// only those within a rigorous bound of the double minimum are re-evaluated in long double.
/// Costs from prefix sums are accurate to about 2^-64 times the total scatter sum w y^2, so
/// only partitions closer than that to the optimum can be confused; the reported energy is
/// recomputed from the labels.
class Solver {
 public:
  Solver(const std::vector<double>& distinct, const std::vector<int>& multiplicity,
         long double shift)
      : m_(static_cast<int>(distinct.size())),
        s1_(distinct.size() + 1, 0),
        s2_(distinct.size() + 1, 0),
        count_(distinct.size() + 1, 0),
        s1d_(distinct.size() + 1, 0),
        base_(distinct.size() + 1, 0),
        based_(distinct.size() + 1, 0),
        screen_(distinct.size() + 1, 0) {
    long double max_y = 0, max_s1 = 0;
    for (std::size_t d = 0; d < distinct.size(); ++d) {
      const long double y = static_cast<long double>(distinct[d]) - shift;
      const long double w = multiplicity[d];
      s1_[d + 1] = s1_[d] + w * y;
      s2_[d + 1] = s2_[d] + w * y * y;
      count_[d + 1] = count_[d] + multiplicity[d];
      s1d_[d + 1] = static_cast<double>(s1_[d + 1]);
      max_y = std::max(max_y, std::fabs(y));
      max_s1 = std::max(max_s1, std::fabs(s1_[d + 1]));
    }
    inverse_.resize(static_cast<std::size_t>(count_.back()) + 1, 0);
    for (std::size_t t = 1; t < inverse_.size(); ++t) inverse_[t] = 1 / static_cast<double>(t);
    // Screening bound. With T = s2[m] (>= every s2[i] and every D value, so |base| <= T),
    // P = max |s1[i]|, Y = max |y| and u = 2^-53, the double evaluation of a candidate value
    //   base[i] - (s1[b] - s1[i])^2 / w
    // errs by at most about u (8 T + 4 P Y): the squared term's error is about 2 |s| ds / w
    // with ds <= 2 u P + u |s| and |s| / w <= Y, plus 5 u T of rounding, and base and the final
    // subtraction add 3 u T. The long double evaluation errs by far less. So the long double
    // minimum is within twice that of the double minimum; the tolerance doubles this again.
    const long double u = std::numeric_limits<double>::epsilon() / 2;
    tolerance_ = static_cast<double>(4 * u * (8 * s2_.back() + 4 * max_s1 * max_y));
  }

  /// Within-cluster sum of squares of distinct values i..j (inclusive), never negative.
  long double cost(int i, int j) const {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j) + 1;
    const long double s = s1_[b] - s1_[a];
    const long double c =
        (s2_[b] - s2_[a]) - s * s / static_cast<long double>(count_[b] - count_[a]);
    return c > 0 ? c : 0;
  }

  /// Fills layer c >= 1 (clusters 0..c cover distinct values 0..j, j in [c, m - K + c]) from
  /// layer c - 1 (prev, defined on [c - 1, m - K + c - 1], and prev_arg, its starts, or null
  /// for c = 1): cur[j], and arg[j], the smallest optimal start of cluster c.
  void fill_layer(int c, int K, const std::vector<long double>& prev, const int* prev_arg,
                  std::vector<long double>& cur, int* arg) {
    prev_arg_ = prev_arg;
    prev_hi_ = m_ - K + c - 1;
    // base[i] = prev[i - 1] - s2[i], so that prev[i - 1] + cost(i, j) =
    // base[i] + s2[j + 1] - (s1[j + 1] - s1[i])^2 / (count[j + 1] - count[i]).
    const int hi = m_ - K + c;
    for (int i = c; i <= hi; ++i) {
      const auto a = static_cast<std::size_t>(i);
      base_[a] = prev[a - 1] - s2_[a];
      based_[a] = static_cast<double>(base_[a]);
    }
    fill(c, hi, c, hi, cur, arg);
  }

 private:
  /// Fills cur[j] and arg[j] for j in [lo, hi] given that the smallest optimal start of the
  /// last cluster of j lies in [opt_lo, opt_hi] (the split index is monotone in j).
  void fill(int lo, int hi, int opt_lo, int opt_hi, std::vector<long double>& cur, int* arg) {
    while (lo <= hi) {
      if (opt_lo == opt_hi) {  // a single candidate for the whole range
        const auto a = static_cast<std::size_t>(opt_lo);
        for (int j = lo; j <= hi; ++j) {
          const auto b = static_cast<std::size_t>(j) + 1;
          const long double s = s1_[b] - s1_[a];
          const long double w = static_cast<long double>(count_[b] - count_[a]);
          cur[b - 1] = base_[a] - s * s / w + s2_[b];
          arg[j] = opt_lo;
        }
        return;
      }
      const int mid = lo + (hi - lo) / 2;
      const auto b = static_cast<std::size_t>(mid) + 1;
      const int last = std::min(mid, opt_hi);
      // The start of the last cluster does not decrease with the number of clusters either
      // (the bound used by Ckmeans.1d.dp): it is at least that of the previous layer.
      const int first = prev_arg_ != nullptr && mid <= prev_hi_
                            ? std::clamp(prev_arg_[mid], opt_lo, last)
                            : opt_lo;
      // Screen in double (omitting the common term s2[b]).
      const double s1b = s1d_[b];
      const int cb = count_[b];
      double low = std::numeric_limits<double>::infinity();
      for (int i = first; i <= last; ++i) {
        const auto a = static_cast<std::size_t>(i);
        const double s = s1b - s1d_[a];
        const double v = based_[a] - s * s * inverse_[static_cast<std::size_t>(cb - count_[a])];
        screen_[a] = v;
        low = std::min(low, v);
      }
      // Decide in long double among the candidates that may be minimal.
      const double threshold = low + tolerance_;
      const long double s1l = s1_[b];
      int best_i = -1;
      long double best = 0;
      for (int i = first; i <= last; ++i) {
        const auto a = static_cast<std::size_t>(i);
        if (!(screen_[a] <= threshold)) continue;
        const long double s = s1l - s1_[a];
        const long double v = base_[a] - s * s / static_cast<long double>(cb - count_[a]);
        if (best_i < 0 || v < best) {  // strict: the smallest optimal index wins ties
          best = v;
          best_i = i;
        }
      }
      cur[b - 1] = best + s2_[b];
      arg[mid] = best_i;
      // Recurse on the shorter side, loop on the other (bounded stack depth).
      if (mid - lo < hi - mid) {
        fill(lo, mid - 1, opt_lo, best_i, cur, arg);
        lo = mid + 1;
        opt_lo = best_i;
      } else {
        fill(mid + 1, hi, best_i, opt_hi, cur, arg);
        hi = mid - 1;
        opt_hi = best_i;
      }
    }
  }

  int m_;
  std::vector<long double> s1_, s2_;  // prefix sums of w y and w y^2
  std::vector<int> count_;            // prefix sums of multiplicities
  std::vector<double> s1d_;           // s1 rounded to double, for screening
  std::vector<double> inverse_;       // inverse_[t] = 1 / t, for screening
  std::vector<long double> base_;     // per layer, see fill_layer
  std::vector<double> based_;         // base rounded to double
  std::vector<double> screen_;        // screened values at the current j
  const int* prev_arg_ = nullptr;     // starts of the previous layer (layers >= 2), ...
  int prev_hi_ = 0;                   // ... defined up to this j
  double tolerance_ = 0;              // screening bound
};

/// The values sorted (stably in the original index, for determinism), with equal values merged.
struct SortedValues {
  std::vector<int> order;         ///< input indices in increasing order of value
  std::vector<double> distinct;   ///< distinct values, increasing
  std::vector<int> multiplicity;  ///< count of each distinct value
  std::vector<int> distinct_of;   ///< distinct index of each input value
};

void check_input(std::span<const double> values, int k) {
  if (k < 1)
    throw std::invalid_argument("kmeans1d: the number of clusters k must be at least 1 (got " +
                                std::to_string(k) + ")");
  if (values.empty()) throw std::invalid_argument("kmeans1d: no values to cluster");
  for (std::size_t t = 0; t < values.size(); ++t)
    if (!std::isfinite(values[t]))
      throw std::invalid_argument("kmeans1d: value " + std::to_string(t) + " is not finite");
  if (values.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("kmeans1d: too many values");
}

SortedValues sort_values(std::span<const double> values) {
  const std::size_t n = values.size();
  SortedValues sv;
  sv.order.resize(n);
  std::iota(sv.order.begin(), sv.order.end(), 0);
  std::stable_sort(sv.order.begin(), sv.order.end(), [&](int a, int b) {
    return values[static_cast<std::size_t>(a)] < values[static_cast<std::size_t>(b)];
  });
  sv.distinct_of.resize(n);
  for (int t : sv.order) {
    const double x = values[static_cast<std::size_t>(t)];
    if (sv.distinct.empty() || x != sv.distinct.back()) {
      sv.distinct.push_back(x == 0 ? 0.0 : x);  // -0 and +0 are one value, stored as +0
      sv.multiplicity.push_back(0);
    }
    sv.multiplicity.back() += 1;
    sv.distinct_of[static_cast<std::size_t>(t)] = static_cast<int>(sv.distinct.size()) - 1;
  }
  return sv;
}

/// start[c * m + j]: smallest optimal start of cluster c when clusters 0..c cover distinct
/// 0..j (K clusters over m distinct values of n in all; empty for K = 1). Layer c only needs
/// j in [c, m - K + c] (the remaining K - 1 - c clusters need values).
std::vector<int> optimal_starts(const SortedValues& sv, int K, std::size_t n) {
  const int m = static_cast<int>(sv.distinct.size());
  std::vector<int> start;
  if (K <= 1) return start;
  // Prefix sums of values shifted by their mean: costs are then differences of quantities of
  // the size of the total scatter rather than of sum x^2 (matters for angles near 180). The
  // shift is computed from the distinct values, so the result (tie-breaking included)
  // depends only on the multiset of values, not on their order.
  long double shift = 0;
  for (int d = 0; d < m; ++d)
    shift += static_cast<long double>(sv.multiplicity[static_cast<std::size_t>(d)]) *
             sv.distinct[static_cast<std::size_t>(d)];
  shift /= static_cast<long double>(n);
  Solver solver(sv.distinct, sv.multiplicity, shift);
  start.assign(static_cast<std::size_t>(K) * static_cast<std::size_t>(m), 0);
  std::vector<long double> prev(static_cast<std::size_t>(m)), cur(static_cast<std::size_t>(m));
  for (int j = 0; j <= m - K; ++j) prev[static_cast<std::size_t>(j)] = solver.cost(0, j);
  for (int c = 1; c < K; ++c) {
    int* arg = start.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(m);
    solver.fill_layer(c, K, prev, c >= 2 ? arg - m : nullptr, cur, arg);
    std::swap(prev, cur);
  }
  return start;
}

/// The label of every value and each cluster's size, by backtracking the optimal starts; sets
/// `first_distinct[c]`, the first distinct value of cluster c.
void label_values(const SortedValues& sv, const std::vector<int>& start, int K, Partition1D& r,
                  std::vector<int>& first_distinct) {
  const int m = static_cast<int>(sv.distinct.size());
  std::vector<int> cluster_of(static_cast<std::size_t>(m));
  first_distinct.assign(static_cast<std::size_t>(K), 0);
  int j = m - 1;
  for (int c = K - 1; c >= 0; --c) {
    const int i = c == 0 ? 0
                         : start[static_cast<std::size_t>(c) * static_cast<std::size_t>(m) +
                                 static_cast<std::size_t>(j)];
    for (int d = i; d <= j; ++d) cluster_of[static_cast<std::size_t>(d)] = c;
    first_distinct[static_cast<std::size_t>(c)] = i;
    j = i - 1;
  }
  const std::size_t n = sv.distinct_of.size();
  r.label.resize(n);
  r.size.assign(static_cast<std::size_t>(K), 0);
  for (std::size_t t = 0; t < n; ++t) {
    const int c = cluster_of[static_cast<std::size_t>(sv.distinct_of[t])];
    r.label[t] = c;
    ++r.size[static_cast<std::size_t>(c)];
  }
}

/// Centroids and energy directly from the labels, two passes in long double over the values in
/// sorted order (so the result is bitwise independent of the input order). Each cluster is
/// shifted by its smallest value, so a cluster of equal values has exactly that centroid and
/// zero energy.
void centroids_and_energy(std::span<const double> values, const SortedValues& sv,
                          const std::vector<int>& first_distinct, Partition1D& r) {
  const std::size_t K = first_distinct.size();
  const int m = static_cast<int>(sv.distinct.size());
  std::vector<long double> base(K), sum(K, 0);
  for (std::size_t c = 0; c < K; ++c)
    base[c] = sv.distinct[static_cast<std::size_t>(first_distinct[c])];
  for (int ti : sv.order) {  // sorted order: the sums do not depend on the input order
    const auto t = static_cast<std::size_t>(ti);
    const auto c = static_cast<std::size_t>(r.label[t]);
    sum[c] += static_cast<long double>(values[t]) - base[c];
  }
  std::vector<long double> mean(K);
  for (std::size_t c = 0; c < K; ++c)
    mean[c] = base[c] + sum[c] / static_cast<long double>(r.size[c]);
  std::vector<long double> dev(K, 0), sq(K, 0);
  for (int ti : sv.order) {
    const auto t = static_cast<std::size_t>(ti);
    const auto c = static_cast<std::size_t>(r.label[t]);
    const long double e = static_cast<long double>(values[t]) - mean[c];
    dev[c] += e;
    sq[c] += e * e;
  }
  long double energy = 0;
  r.centroid.resize(K);
  for (std::size_t c = 0; c < K; ++c) {
    // Corrected two-pass formula: removes the residual of the rounded mean.
    const long double e = sq[c] - dev[c] * dev[c] / static_cast<long double>(r.size[c]);
    energy += e > 0 ? e : 0;
    // The mean lies within the cluster's range; clamping keeps centroids strictly increasing
    // (clusters are disjoint ranges of sorted values) despite rounding.
    const double lo = sv.distinct[static_cast<std::size_t>(first_distinct[c])];
    const double hi =
        sv.distinct[static_cast<std::size_t>(c + 1 < K ? first_distinct[c + 1] - 1 : m - 1)];
    r.centroid[c] = std::clamp(static_cast<double>(mean[c]), lo, hi);
  }
  r.energy = static_cast<double>(energy);
}

}  // namespace

Partition1D kmeans1d(std::span<const double> values, int k) {
  check_input(values, k);
  const SortedValues sv = sort_values(values);
  const int K = std::min(k, static_cast<int>(sv.distinct.size()));
  const std::vector<int> start = optimal_starts(sv, K, values.size());
  Partition1D r;
  std::vector<int> first_distinct;
  label_values(sv, start, K, r, first_distinct);
  centroids_and_energy(values, sv, first_distinct, r);
  return r;
}

}  // namespace voussoir
