// Incremental evaluation of the contact, gap and overlap errors: after some elements of a
// structure change, only the contacts touching them are evaluated again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// Evaluates a structure once, then re-evaluates only what changed. metrics() is always
/// exactly evaluate(structure, options) of the current structure (every value bit for bit;
/// only the diagnostics refined_contacts / exact_contacts can differ, since they count the
/// refinements that earlier calls left in the cache).
///
/// The structure is kept by reference: the caller owns it, may change its elements (bodies,
/// faces, caps, side_of_edge) and its contacts' face indices, and must then call update().
/// The number and order of elements and contacts, and each contact's two elements, must not
/// change. Not thread-safe (it runs its own work in parallel).
class IncrementalEvaluator {
 public:
  /// The cached values an update() replaced, for revert(). Move-only.
  class Undo {
   public:
    Undo() noexcept;
    /// Moves the record.
    ///@{
    Undo(Undo&&) noexcept;
    Undo& operator=(Undo&&) noexcept;
    ///@}
    ~Undo();
    /// True for a default-constructed, moved-from or reverted record.
    bool empty() const noexcept { return !data_; }

   private:
    friend class IncrementalEvaluator;
    struct Data;
    std::unique_ptr<Data> data_;
  };

  /// Evaluates every element and contact of `structure`. Throws what evaluate() throws.
  explicit IncrementalEvaluator(const Structure& structure, MetricOptions options = {});
  /// The structure must outlive the evaluator.
  IncrementalEvaluator(const Structure&& structure, MetricOptions options = {}) = delete;
  /// Movable, not copyable.
  ///@{
  IncrementalEvaluator(IncrementalEvaluator&&) noexcept;
  IncrementalEvaluator& operator=(IncrementalEvaluator&&) noexcept;
  ///@}
  ~IncrementalEvaluator();

  /// Re-evaluates the volumes of `changed_elements` (any order, repeats allowed) and every
  /// contact with one of them on either side; call it also after changing a contact's face
  /// indices, naming one of its elements. Returns the replaced cache entries. On an exception
  /// (an invalid index, or one evaluate() would throw) the cache is left unchanged.
  Undo update(std::span<const int> changed_elements);

  /// Restores the cache as it was before the update() that returned `undo`; the caller
  /// restores the structure's elements itself. Outstanding undos must be reverted newest
  /// first, and an undo whose update was followed by one whose undo was dropped (accepted)
  /// can no longer be reverted: both misuses throw std::logic_error.
  void revert(Undo&& undo);

  /// The metrics of the current structure: O(contacts) aggregation of the cache, plus the
  /// refinement of enclosures too loose to round (kept in the cache).
  Metrics metrics();

  /// The contacts (indices into structure.contacts) with `element` on either side.
  std::span<const int> contacts_of(int element) const;

  /// Number of contacts evaluated so far (construction and updates), for diagnostics.
  std::size_t contacts_evaluated() const;

  /// The options the structure is evaluated with.
  const MetricOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voussoir
