// An assembly sequence: the blocks placed course by course from the supports, each partial
// structure checked for equilibrium, with the falsework it needs.
#pragma once

#include <vector>

#include "voussoir/analysis/equilibrium.h"

namespace voussoir {

/// One step: a course placed, and the falsework the structure built so far needs.
struct AssemblyStep {
  std::vector<int> placed;  ///< the blocks placed at this step, ascending
  Falsework falsework;      ///< of all blocks placed so far
};

/// The assembly sequence by courses: the steps and the falsework each needs.
struct AssemblySequence {
  /// Course k (k = 1, 2, ...) holds the free blocks k interfaces away from the supports; a
  /// last step holds the blocks that no chain of interfaces joins to a support.
  std::vector<AssemblyStep> steps;
  /// The first step (from 1) from which every step stands without falsework; 0 when the last
  /// one needs falsework (the structure does not stand on its own).
  int self_supporting_from = 0;
};

/// The courses of free blocks by their distance (in interfaces) from the supports, each
/// ascending; blocks joined to no support in a last course.
std::vector<std::vector<int>> courses(const EquilibriumModel& model);

/// Places the courses one by one and solves each partial structure's least falsework (in
/// parallel; the result does not depend on the number of threads). `whole`, when given, is the
/// whole structure's least falsework already solved (EquilibriumState::falsework under
/// self-weight): the last step, which places every block, takes it instead of solving again.
AssemblySequence assembly_sequence(const EquilibriumModel& model, const EquilibriumOptions& options,
                                   const Falsework* whole = nullptr);

}  // namespace voussoir
