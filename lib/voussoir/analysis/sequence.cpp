#include "voussoir/analysis/sequence.h"

#include <algorithm>

#include "voussoir/parallel.h"

namespace voussoir {

std::vector<std::vector<int>> courses(const EquilibriumModel& model) {
  const int n = static_cast<int>(model.blocks.size());
  std::vector<std::vector<int>> neighbours(n);
  for (const Interface& in : model.interfaces) {
    neighbours[in.element[0]].push_back(in.element[1]);
    neighbours[in.element[1]].push_back(in.element[0]);
  }
  std::vector<int> distance(n, -1), frontier;
  for (int b = 0; b < n; ++b)
    if (model.support[b]) distance[b] = 0, frontier.push_back(b);
  std::vector<std::vector<int>> out;
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int b : frontier)
      for (int c : neighbours[b])
        if (distance[c] < 0) distance[c] = distance[b] + 1, next.push_back(c);
    std::sort(next.begin(), next.end());
    if (!next.empty()) out.push_back(next);
    frontier = std::move(next);
  }
  std::vector<int> unreached;
  for (int b = 0; b < n; ++b)
    if (distance[b] < 0) unreached.push_back(b);
  if (!unreached.empty()) out.push_back(unreached);
  return out;
}

AssemblySequence assembly_sequence(const EquilibriumModel& model, const EquilibriumOptions& options,
                                   const Falsework* whole) {
  const std::vector<std::vector<int>> order = courses(model);
  AssemblySequence out;
  out.steps.resize(order.size());
  std::vector<std::vector<char>> placed(order.size());
  std::vector<char> so_far = model.support;
  for (std::size_t s = 0; s < order.size(); ++s) {
    for (int b : order[s]) so_far[b] = 1;
    placed[s] = so_far;
    out.steps[s].placed = order[s];
  }
  const std::size_t to_solve = whole && !order.empty() ? order.size() - 1 : order.size();
  if (to_solve < order.size()) out.steps.back().falsework = *whole;
  parallel_for_each_index(to_solve, [&](std::size_t s) {
    out.steps[s].falsework = least_falsework(model, options, placed[s]);
  });
  for (int s = static_cast<int>(out.steps.size()); s > 0; --s) {
    if (!out.steps[s - 1].falsework.blocks.empty()) break;
    out.self_supporting_from = s;
  }
  return out;
}

}  // namespace voussoir
