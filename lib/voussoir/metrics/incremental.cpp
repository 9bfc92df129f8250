// Incremental evaluation: evaluate()'s per-element and per-contact data kept between calls.
//
// Why the results are exactly evaluate()'s: every reported value is the correctly rounded
// exact value (or an exact maximum of such), so it depends only on the current elements and
// never on which enclosure a cached entry holds. Entries that were evaluated against an
// older mean volume, or refined by an earlier metrics(), are just as valid (or tighter) for
// the current structure as long as their two elements did not change — and update()
// re-evaluates exactly the entries whose elements did.
#include "voussoir/metrics/incremental.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "voussoir/metrics/detail/evaluation.h"

namespace voussoir {

using detail::ContactRaw;
using detail::ElementVolume;

struct IncrementalEvaluator::Impl {
  const Structure* structure = nullptr;
  MetricOptions options;
  std::vector<ElementVolume> volumes;  ///< indexed like structure->elements
  std::vector<ContactRaw> raws;        ///< indexed like structure->contacts
  /// The contacts of element e are incident[incident_start[e] .. incident_start[e + 1]).
  std::vector<int> incident_start, incident;
  /// Each contact's elements at construction (they must not change).
  std::vector<std::array<int, 2>> contact_elements;
  std::size_t evaluated = 0;
  /// Names the cache's current content; each update() moves to a new one, revert() back.
  std::uint64_t state = 0, next_state = 1;

  /// Throws std::logic_error if the structure's elements or contacts were added, removed or
  /// re-paired since construction.
  void check_shape(const char* what) const {
    const Structure& s = *structure;
    bool same = s.elements.size() == volumes.size() && s.contacts.size() == raws.size();
    for (std::size_t k = 0; same && k < raws.size(); ++k)
      same = s.contacts[k].element == contact_elements[k];
    if (!same)
      throw std::logic_error(std::string(what) +
                             ": the structure's elements or contacts changed in number or pairing "
                             "since the IncrementalEvaluator was made");
  }
};

struct IncrementalEvaluator::Undo::Data {
  const IncrementalEvaluator::Impl* owner = nullptr;
  std::uint64_t state_before = 0, state_after = 0;
  std::vector<int> elements;           ///< sorted, distinct
  std::vector<ElementVolume> volumes;  ///< their previous cache entries
  std::vector<std::size_t> contacts;   ///< sorted, distinct
  std::vector<ContactRaw> raws;        ///< their previous cache entries
};

IncrementalEvaluator::Undo::Undo() noexcept = default;
IncrementalEvaluator::Undo::Undo(Undo&&) noexcept = default;
IncrementalEvaluator::Undo& IncrementalEvaluator::Undo::operator=(Undo&&) noexcept = default;
IncrementalEvaluator::Undo::~Undo() = default;

IncrementalEvaluator::IncrementalEvaluator(const Structure& structure, MetricOptions options)
    : impl_(std::make_unique<Impl>()) {
  detail::check_definition_applies(structure, options.definition);
  Impl& im = *impl_;
  im.structure = &structure;
  im.options = options;
  const int n = static_cast<int>(structure.elements.size());
  const std::size_t nc = structure.contacts.size();

  // Element -> contacts adjacency (CSR), contacts in increasing order per element.
  im.incident_start.assign(n + 1, 0);
  im.contact_elements.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto el = structure.contacts[k].element;
    im.contact_elements[k] = el;
    for (int side = 0; side < 2; ++side) {
      if (el[side] < 0 || el[side] >= n)
        throw std::invalid_argument("IncrementalEvaluator: contact " + std::to_string(k) +
                                    " names element " + std::to_string(el[side]) + " of " +
                                    std::to_string(n));
      if (side == 0 || el[1] != el[0]) ++im.incident_start[el[side] + 1];
    }
  }
  for (int e = 0; e < n; ++e) im.incident_start[e + 1] += im.incident_start[e];
  im.incident.resize(im.incident_start[n]);
  std::vector<int> fill(im.incident_start.begin(), im.incident_start.end() - 1);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto el = structure.contacts[k].element;
    im.incident[fill[el[0]]++] = static_cast<int>(k);
    if (el[1] != el[0]) im.incident[fill[el[1]]++] = static_cast<int>(k);
  }

  std::vector<int> elements(n);
  for (int e = 0; e < n; ++e) elements[e] = e;
  std::vector<std::size_t> contacts(nc);
  for (std::size_t k = 0; k < nc; ++k) contacts[k] = k;
  im.volumes = detail::element_volumes(structure, elements);
  im.raws = detail::evaluate_contacts(structure, options.definition,
                                      detail::total_volume(im.volumes), contacts);
  im.evaluated = nc;
}

IncrementalEvaluator::IncrementalEvaluator(IncrementalEvaluator&&) noexcept = default;
IncrementalEvaluator& IncrementalEvaluator::operator=(IncrementalEvaluator&&) noexcept = default;
IncrementalEvaluator::~IncrementalEvaluator() = default;

IncrementalEvaluator::Undo IncrementalEvaluator::update(std::span<const int> changed_elements) {
  Impl& im = *impl_;
  im.check_shape("IncrementalEvaluator::update");
  const Structure& s = *im.structure;
  const int n = static_cast<int>(s.elements.size());

  std::vector<int> elements(changed_elements.begin(), changed_elements.end());
  for (int e : elements)
    if (e < 0 || e >= n)
      throw std::out_of_range("IncrementalEvaluator::update: element " + std::to_string(e) +
                              " of " + std::to_string(n));
  std::sort(elements.begin(), elements.end());
  elements.erase(std::unique(elements.begin(), elements.end()), elements.end());
  std::vector<std::size_t> contacts;
  for (int e : elements)
    for (int k : contacts_of(e)) contacts.push_back(static_cast<std::size_t>(k));
  std::sort(contacts.begin(), contacts.end());
  contacts.erase(std::unique(contacts.begin(), contacts.end()), contacts.end());

  // Evaluate into fresh entries first, so that an exception leaves the cache as it was. The
  // total volume is summed in index order, like evaluate() does.
  std::vector<ElementVolume> volumes = detail::element_volumes(s, elements);
  certified::ApproxDD total(0.0);
  for (int i = 0, j = 0; i < n; ++i) {
    const bool changed = j < static_cast<int>(elements.size()) && elements[j] == i;
    total = total + (changed ? volumes[j++].enclosure : im.volumes[i].enclosure);
  }
  std::vector<ContactRaw> raws =
      detail::evaluate_contacts(s, im.options.definition, total, contacts);

  for (std::size_t j = 0; j < elements.size(); ++j) std::swap(im.volumes[elements[j]], volumes[j]);
  for (std::size_t j = 0; j < contacts.size(); ++j) std::swap(im.raws[contacts[j]], raws[j]);
  im.evaluated += contacts.size();

  Undo undo;
  undo.data_ = std::make_unique<Undo::Data>();
  Undo::Data& d = *undo.data_;
  d.owner = &im;
  d.state_before = im.state;
  d.state_after = im.state = im.next_state++;
  d.elements = std::move(elements);
  d.volumes = std::move(volumes);
  d.contacts = std::move(contacts);
  d.raws = std::move(raws);
  return undo;
}

void IncrementalEvaluator::revert(Undo&& undo) {
  Impl& im = *impl_;
  if (undo.empty())
    throw std::invalid_argument("IncrementalEvaluator::revert: the undo record is empty");
  Undo::Data& d = *undo.data_;
  if (d.owner != &im)
    throw std::logic_error(
        "IncrementalEvaluator::revert: the undo record belongs to another evaluator");
  if (d.state_after != im.state)
    throw std::logic_error(
        "IncrementalEvaluator::revert: not the latest update in effect (revert newest first, "
        "and not past an update whose undo was dropped)");
  for (std::size_t j = 0; j < d.elements.size(); ++j)
    std::swap(im.volumes[d.elements[j]], d.volumes[j]);
  for (std::size_t j = 0; j < d.contacts.size(); ++j) std::swap(im.raws[d.contacts[j]], d.raws[j]);
  im.state = d.state_before;
  undo.data_.reset();
}

Metrics IncrementalEvaluator::metrics() {
  Impl& im = *impl_;
  im.check_shape("IncrementalEvaluator::metrics");
  return detail::aggregate(*im.structure, im.options, im.volumes, im.raws);
}

std::span<const int> IncrementalEvaluator::contacts_of(int element) const {
  const Impl& im = *impl_;
  if (element < 0 || element + 1 >= static_cast<int>(im.incident_start.size()))
    throw std::out_of_range("IncrementalEvaluator::contacts_of: element " +
                            std::to_string(element));
  const int first = im.incident_start[element], last = im.incident_start[element + 1];
  return std::span<const int>(im.incident).subspan(first, last - first);
}

std::size_t IncrementalEvaluator::contacts_evaluated() const { return impl_->evaluated; }

const MetricOptions& IncrementalEvaluator::options() const { return impl_->options; }

}  // namespace voussoir
