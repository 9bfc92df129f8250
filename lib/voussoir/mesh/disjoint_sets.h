// Union-find over 0 .. n-1 (path halving; the smaller index is the root of a union, so roots
// do not depend on the order of unions within a set), with set sizes.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace voussoir {

/// Union-find over 0 .. n-1, with set sizes; roots do not depend on the order of unions.
struct DisjointSets {
  std::vector<int> parent;  ///< parent[x]: x's parent, itself at a root
  std::vector<int> size;    ///< size[r]: number of elements in the set whose root is r
  /// n singleton sets.
  explicit DisjointSets(std::size_t n) : parent(n), size(n, 1) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  /// The root of x's set.
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  /// Joins the sets of a and b.
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

}  // namespace voussoir
