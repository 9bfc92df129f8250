#include "voussoir/merge/merge_by_shape.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "voussoir/metrics/incremental.h"
#include "voussoir/parallel.h"

namespace voussoir {

int smallest_template_count(const PolyMesh& base_mesh) {
  std::set<std::size_t> sides;
  for (const auto& face : base_mesh.faces) sides.insert(face.size());
  return static_cast<int>(sides.size());
}

namespace {

int mod(int a, int n) { return ((a % n) + n) % n; }

/// A class of elements under construction: members ascending, the first the reference whose
/// corners the others correspond to.
struct Group {
  std::vector<int> members;
  int key = 0;  ///< only groups with the same key may be joined
  int sides = 0;
  Template tmpl;
  bool alive = true;
};

/// Ward's criterion for one pair and the rotation it was found under.
struct PairCost {
  double cost = 0;
  int rotation = 0;  ///< group a's template corner k corresponds to b's corner k + rotation
};

/// A proposed join: everything that changes, computed before anything is changed.
struct Join {
  int keep = -1, moved = -1;
  std::vector<int> members;
  std::vector<int> shifts;  ///< new shift of each member of `moved`, in its member order
  Template tmpl;
  std::vector<RigidTransform> placement;  ///< of each member
  std::vector<Element> elements;          ///< of each member
};

class ShapeMerger {
 public:
  ShapeMerger(const BuildResult& b, const ShapeMergeOptions& o)
      : build_(b), options_(o), structure_(b.replaced) {
    const int nf = static_cast<int>(b.planes.size());
    raw_.resize(nf);
    tbb::parallel_for(0, nf, [&](int f) { raw_[f] = element_corners(b.planes[f]); });
    if (o.within_classes)
      start_from_elements();
    else
      start_from_classes();
    evaluator_ = std::make_unique<IncrementalEvaluator>(structure_, b.options.metrics);
    metrics_ = evaluator_->metrics();
    init_costs();
  }

  int count() const { return alive_; }
  std::size_t contacts_evaluated() const { return evaluator_->contacts_evaluated(); }
  const Metrics& metrics() const { return metrics_; }

  /// One step: the closest pairs evaluated, the best applied. When none of them is a valid
  /// join, the next as many are tried (in fixed-count mode; with keep_eq3 the step ends).
  /// False when no join is left.
  bool step(ShapeMergeResult& result) {
    const std::size_t chunk =
        options_.candidates > 0 ? static_cast<std::size_t>(options_.candidates) : costs_.size();
    std::vector<std::pair<int, int>> ranked = ranked_pairs(chunk);
    std::optional<Join> best;
    int evaluated = 0;
    for (std::size_t from = 0; !best && from < costs_.size(); from += chunk) {
      if (from > 0 && options_.keep_eq3) break;
      if (from > 0 && ranked.size() < costs_.size()) ranked = ranked_pairs(costs_.size());
      const std::size_t to = std::min(ranked.size(), from + chunk);
      best = best_join(ranked, from, to, result);
      evaluated += static_cast<int>(to - from);
    }
    if (!best) return false;
    const int joined = static_cast<int>(
        std::min(groups_[best->keep].members.size(), groups_[best->moved].members.size()));
    apply(std::move(*best));
    result.steps.push_back({alive_, joined, metrics_.errors, evaluated, 0});
    return true;
  }

  /// Of the joins of ranked[from, to), the valid one with the lowest largest error/threshold
  /// ratio (with keep_eq3, of those that keep Eq. 3; with keeps_standing, of those that pass it).
  std::optional<Join> best_join(const std::vector<std::pair<int, int>>& ranked, std::size_t from,
                                std::size_t to, ShapeMergeResult& result) {
    if (options_.keeps_standing) return best_standing_join(ranked, from, to, result);
    std::optional<Join> best;
    double best_score = 0;
    for (std::size_t i = from; i < to; ++i) {
      std::optional<Join> join = propose(ranked[i].first, ranked[i].second);
      ++result.trials;
      const std::optional<std::pair<double, bool>> score = join ? evaluate(*join) : std::nullopt;
      if (!score) {
        ++result.invalid;
        continue;
      }
      if (options_.keep_eq3 && !score->second) {
        ++result.rejected_eq3;
        continue;
      }
      if (!best || score->first < best_score) best_score = score->first, best = std::move(join);
    }
    return best;
  }

  /// best_join() with keeps_standing: the valid joins by their score (ties in ranked order),
  /// each tried in M' until one passes.
  std::optional<Join> best_standing_join(const std::vector<std::pair<int, int>>& ranked,
                                         std::size_t from, std::size_t to,
                                         ShapeMergeResult& result) {
    std::vector<std::pair<double, Join>> valid;
    for (std::size_t i = from; i < to; ++i) {
      std::optional<Join> join = propose(ranked[i].first, ranked[i].second);
      ++result.trials;
      const std::optional<std::pair<double, bool>> score = join ? evaluate(*join) : std::nullopt;
      if (!score)
        ++result.invalid;
      else if (options_.keep_eq3 && !score->second)
        ++result.rejected_eq3;
      else
        valid.emplace_back(score->first, std::move(*join));
    }
    std::stable_sort(valid.begin(), valid.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [score, join] : valid) {
      swap_elements(join);
      const bool stands = options_.keeps_standing(structure_);
      swap_elements(join);
      if (stands) return std::move(join);
      ++result.rejected_unstable;
    }
    return std::nullopt;
  }

  /// The classes, numbered in order of first appearance, and the incremental M'.
  ElementClasses classes() const {
    const int nf = static_cast<int>(group_of_.size());
    ElementClasses c;
    c.cls.assign(nf, -1);
    c.shift = shift_;
    std::map<int, int> renumber;
    for (int f = 0; f < nf; ++f) {
      auto [it, inserted] = renumber.emplace(group_of_[f], c.size());
      if (inserted) {
        c.reference.push_back(f);
        c.count.push_back(0);
      }
      c.cls[f] = it->second;
      ++c.count[it->second];
    }
    return c;
  }

  /// The template of each class of classes(), in its numbering.
  std::vector<const Template*> templates() const {
    std::vector<const Template*> out;
    std::set<int> seen;
    for (int g : group_of_)
      if (seen.insert(g).second) out.push_back(&groups_[g].tmpl);
    return out;
  }

 private:
  void start_from_classes() {
    const ElementClasses& c = build_.classes;
    group_of_ = c.cls;
    shift_ = c.shift;
    groups_.resize(c.size());
    for (int f = 0; f < static_cast<int>(c.cls.size()); ++f) groups_[c.cls[f]].members.push_back(f);
    for (int g = 0; g < c.size(); ++g) {
      groups_[g].sides = static_cast<int>(build_.base.mesh.faces[c.reference[g]].size());
      groups_[g].key = groups_[g].sides;
      groups_[g].tmpl = build_.replacement.templates[g];
    }
    alive_ = c.size();
  }

  /// One group per element, its own template; the shift of each element relative to its
  /// build class's reference is kept, so that a group that grows into a whole build class
  /// has exactly the build's correspondence (and template).
  void start_from_elements() {
    const ElementClasses& c = build_.classes;
    const int nf = static_cast<int>(c.cls.size());
    group_of_.resize(nf);
    shift_.assign(nf, 0);
    groups_.resize(nf);
    parallel_for_each_index(nf, [&](std::size_t i) {
      const int f = static_cast<int>(i);
      Group& g = groups_[f];
      g.members = {f};
      g.key = c.cls[f];
      g.sides = static_cast<int>(build_.base.mesh.faces[f].size());
      const std::vector<std::vector<Vec3>> corners{corresponding_corners(raw_[f], 0)};
      g.tmpl = class_template(corners, {0});
      const RigidTransform t = best_rigid_transform(g.tmpl.corners, corners[0]);
      structure_.elements[f] = placed_element(g.tmpl, t, 0, f);
    });
    for (int f = 0; f < nf; ++f) group_of_[f] = f;
    for (Contact& k : structure_.contacts) refresh_faces(k);
    alive_ = nf;
  }

  void refresh_faces(Contact& k) const {
    k.face = facing_faces(build_.base.topology.edges[k.base_edge], structure_.elements);
  }

  // --- Ward's criterion ----------------------------------------------------------------

  /// The rotation under which group a's template corner k corresponds to b's k + r: in
  /// within_classes mode the build's correspondence, otherwise the best alignment.
  PairCost pair_cost(int a, int b) const {
    const Group& ga = groups_[a];
    const Group& gb = groups_[b];
    const double na = static_cast<double>(ga.members.size()),
                 nb = static_cast<double>(gb.members.size());
    const double weight = na * nb / (na + nb);
    auto residual = [&](int r) {
      const std::vector<Vec3> rotated = corresponding_corners(gb.tmpl.corners, r);
      const RigidTransform t = best_rigid_transform(rotated, ga.tmpl.corners);
      return alignment_residual(t, rotated, ga.tmpl.corners);
    };
    if (options_.within_classes) {
      const ElementClasses& c = build_.classes;
      const int r = mod(c.shift[gb.members[0]] - c.shift[ga.members[0]], ga.sides);
      return {weight * residual(r), r};
    }
    PairCost best{std::numeric_limits<double>::infinity(), 0};
    for (int r = 0; r < ga.sides; ++r) {
      const double cost = weight * residual(r);
      if (cost < best.cost) best = {cost, r};
    }
    return best;
  }

  void compute_costs(const std::vector<std::pair<int, int>>& pairs) {
    std::vector<PairCost> costs(pairs.size());
    tbb::parallel_for(std::size_t(0), pairs.size(), [&](std::size_t i) {
      costs[i] = pair_cost(pairs[i].first, pairs[i].second);
    });
    for (std::size_t i = 0; i < pairs.size(); ++i) costs_[pairs[i]] = costs[i];
  }

  void init_costs() {
    std::map<int, std::vector<int>> by_key;
    for (int g = 0; g < static_cast<int>(groups_.size()); ++g)
      if (groups_[g].alive) by_key[groups_[g].key].push_back(g);
    std::vector<std::pair<int, int>> pairs;
    for (const auto& [key, gs] : by_key)
      for (std::size_t i = 0; i < gs.size(); ++i)
        for (std::size_t j = i + 1; j < gs.size(); ++j) pairs.emplace_back(gs[i], gs[j]);
    compute_costs(pairs);
  }

  /// The `count` pairs with the lowest costs, in order (ties: lower ids).
  std::vector<std::pair<int, int>> ranked_pairs(std::size_t count) const {
    std::vector<std::tuple<double, int, int>> all;
    all.reserve(costs_.size());
    for (const auto& [p, c] : costs_) all.emplace_back(c.cost, p.first, p.second);
    const std::size_t n = std::min(all.size(), count);
    std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end());
    std::vector<std::pair<int, int>> out;
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(std::get<1>(all[i]), std::get<2>(all[i]));
    return out;
  }

  // --- joins ---------------------------------------------------------------------------

  /// The join of groups a and b, or nothing when its template or a placed element is not a
  /// valid element. Changes nothing.
  std::optional<Join> propose(int a, int b) const {
    const PairCost pc = costs_.at({a, b});
    Join j;
    const bool a_first = groups_[a].members[0] < groups_[b].members[0];
    j.keep = a_first ? a : b;
    j.moved = a_first ? b : a;
    const int L = groups_[a].sides;
    const int rotation = a_first ? pc.rotation : mod(-pc.rotation, L);
    const Group& keep = groups_[j.keep];
    const Group& moved = groups_[j.moved];
    std::merge(keep.members.begin(), keep.members.end(), moved.members.begin(), moved.members.end(),
               std::back_inserter(j.members));
    for (int f : moved.members) j.shifts.push_back(mod(shift_[f] + rotation, L));
    // Corners in the joined member order; class_template takes indices into them.
    std::vector<std::vector<Vec3>> corners(j.members.size());
    std::vector<int> index(j.members.size()), shift(j.members.size());
    for (std::size_t i = 0, k = 0, m = 0; i < j.members.size(); ++i) {
      index[i] = static_cast<int>(i);
      const int f = j.members[i];
      shift[i] = k < keep.members.size() && keep.members[k] == f ? (++k, shift_[f]) : j.shifts[m++];
      corners[i] = corresponding_corners(raw_[f], shift[i]);
    }
    try {
      j.tmpl = class_template(corners, index);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    j.placement.resize(j.members.size());
    j.elements.resize(j.members.size());
    std::vector<char> ok(j.members.size(), 1);
    tbb::parallel_for(std::size_t(0), j.members.size(), [&](std::size_t i) {
      const int f = j.members[i];
      try {
        j.placement[i] = best_rigid_transform(j.tmpl.corners, corners[i]);
        j.elements[i] = placed_element(j.tmpl, j.placement[i], shift[i], f);
      } catch (const std::exception&) {
        ok[i] = 0;
      }
    });
    if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return std::nullopt;
    return j;
  }

  /// Exchanges the join's elements with M''s (a second call undoes the first) and updates
  /// the facing faces of their contacts.
  void swap_elements(Join& j) {
    for (std::size_t i = 0; i < j.members.size(); ++i)
      std::swap(structure_.elements[j.members[i]], j.elements[i]);
    for (int f : j.members)
      for (int k : evaluator_->contacts_of(f)) refresh_faces(structure_.contacts[k]);
  }

  /// Puts the join's elements into M' and updates the evaluation.
  IncrementalEvaluator::Undo swap_in(Join& j) {
    swap_elements(j);
    return evaluator_->update(j.members);
  }

  /// The largest error/threshold ratio with the join in place and whether Eq. 3 holds;
  /// nothing if evaluating it throws. Leaves everything as it was.
  std::optional<std::pair<double, bool>> evaluate(Join& j) {
    std::optional<std::pair<double, bool>> score;
    try {
      IncrementalEvaluator::Undo undo = swap_in(j);
      const Metrics m = evaluator_->metrics();
      score = {largest_threshold_ratio(m.errors, m.thresholds), m.pass.all()};
      evaluator_->revert(std::move(undo));
    } catch (const std::exception&) {
      score.reset();
    }
    swap_elements(j);
    return score;
  }

  void apply(Join j) {
    swap_in(j);
    metrics_ = evaluator_->metrics();
    Group& keep = groups_[j.keep];
    Group& moved = groups_[j.moved];
    for (std::size_t i = 0; i < moved.members.size(); ++i) {
      shift_[moved.members[i]] = j.shifts[i];
      group_of_[moved.members[i]] = j.keep;
    }
    keep.members = std::move(j.members);
    keep.tmpl = std::move(j.tmpl);
    moved.alive = false;
    moved.members.clear();
    --alive_;
    std::vector<std::pair<int, int>> renewed;
    for (auto it = costs_.begin(); it != costs_.end();) {
      const auto [a, b] = it->first;
      if (a == j.moved || b == j.moved || a == j.keep || b == j.keep) {
        if (a != j.moved && b != j.moved) renewed.push_back(it->first);
        it = costs_.erase(it);
      } else {
        ++it;
      }
    }
    compute_costs(renewed);
  }

  const BuildResult& build_;
  const ShapeMergeOptions& options_;
  std::vector<std::vector<Vec3>> raw_;  ///< element_corners of each element's planes
  std::vector<int> group_of_;
  std::vector<int> shift_;  ///< f's vertex corresponding to its group reference's vertex 0
  std::vector<Group> groups_;
  int alive_ = 0;
  std::map<std::pair<int, int>, PairCost> costs_;  ///< of the pairs that may be joined, a < b
  Structure structure_;                            ///< M'
  std::unique_ptr<IncrementalEvaluator> evaluator_;
  Metrics metrics_;
};

/// Describes the merger's classes in the build, rebuilt from scratch, and checks that the
/// rebuild has the incremental templates.
void update_build(BuildResult& build, const ShapeMerger& merger) {
  build.classes = merger.classes();
  build.replacement = replace_by_templates(build.planes, build.classes);
  const std::vector<const Template*> incremental = merger.templates();
  for (int c = 0; c < build.classes.size(); ++c)
    if (build.replacement.templates[c].corners != incremental[c]->corners)
      throw std::logic_error("merge by shape: the rebuilt templates differ from the incremental");
  build.replaced = replaced_structure(build.base, build.replacement, build.classes);
  build.metrics = merger.metrics();
}

}  // namespace

void check_target_templates(const PolyMesh& base_mesh, int target) {
  const int n = static_cast<int>(base_mesh.faces.size());
  if (target > n)
    throw std::invalid_argument(fmt::format(
        "the target template count {} is above N = {}, the number of elements", target, n));
  const int smallest = smallest_template_count(base_mesh);
  if (target < smallest)
    throw std::invalid_argument(fmt::format(
        "the target template count {} is below {}: the base mesh has polygons of {} different "
        "numbers of sides, and a template fits only polygons of its own number of sides; ask "
        "for at least {}",
        target, smallest, smallest, smallest));
}

ShapeMergeResult merge_by_shape(BuildResult& build, const ShapeMergeOptions& options,
                                Progress* progress) {
  check_target_templates(build.base.mesh, options.target_templates);
  if (options.candidates < 0)
    throw std::invalid_argument("merge by shape: the candidate count must be at least 0");
  const auto start = std::chrono::steady_clock::now();
  ShapeMerger merger(build, options);
  ShapeMergeResult result;
  result.templates_before = merger.count();
  result.metrics_before = merger.metrics();
  const int total = merger.count() - options.target_templates;
  while (merger.count() > options.target_templates) {
    if (options.out_of_budget && options.out_of_budget(result.trials)) {
      result.stopped_by_budget = true;
      break;
    }
    if (!merger.step(result)) break;
    result.steps.back().seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (progress)
      progress->report({"merge (shapes)", result.templates_before - merger.count(), total,
                        fmt::format("K_S {}, largest error/threshold {:.3g}", merger.count(),
                                    largest_threshold_ratio(merger.metrics().errors,
                                                            merger.metrics().thresholds))});
  }
  if (progress) progress->report({"merge (shapes)", total, total, "done"}, true);
  result.contacts_evaluated = merger.contacts_evaluated();
  update_build(build, merger);
  return result;
}

}  // namespace voussoir
