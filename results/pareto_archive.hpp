// Exact non-dominated set of objective vectors under minimisation, kept
// incrementally as results arrive.
//
// Domination (the paper's definition, non-strict): a dominates b iff
// a_k <= b_k for every k and a_k < b_k for at least one k. Two identical
// vectors do not dominate each other, so both stay in the archive (with
// distinct case ids). With this rule the archive after any sequence of
// inserts is exactly {x : no inserted y dominates x}, which depends only on
// the set inserted, never on the order.
//
// Vectors with a non-finite component never enter (a NaN compares false and
// would break transitivity). Not thread-safe; one owner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace vivfarm::results {

// True iff a dominates b (both of the same length) under minimisation.
bool dominates(std::span<const double> a, std::span<const double> b);

struct ParetoMember {
  std::int64_t case_id = 0;
  std::vector<double> objectives;
};

struct ParetoInsertOutcome {
  bool entered = false;               // the vector is now on the front
  std::vector<std::int64_t> evicted;  // members it dominated, removed (ascending case id)
};

class ParetoArchive {
 public:
  explicit ParetoArchive(std::size_t dimension);

  // Offers one result. A case id already on the front is ignored (entered =
  // false, nothing evicted): an id names one vector.
  ParetoInsertOutcome insert(std::int64_t case_id, std::span<const double> objectives);

  std::size_t dimension() const { return dimension_; }
  std::size_t size() const { return ids_.size(); }
  bool empty() const { return ids_.empty(); }
  bool contains(std::int64_t case_id) const;

  // The front, sorted by case id (a deterministic order independent of history).
  std::vector<ParetoMember> members() const;
  std::vector<std::int64_t> case_ids() const;  // ascending
  // The objectives of a member, or nullopt if the id is not on the front.
  std::optional<std::vector<double>> objectives_of(std::int64_t case_id) const;

  // Member i, 0 <= i < size(), in storage order: unspecified, and changed by
  // every insert that enters. For scans that do not need an order.
  std::int64_t id_at(std::size_t i) const { return ids_[i]; }
  std::span<const double> objectives_at(std::size_t i) const;

 private:
  void remove_at(std::size_t index);

  std::size_t dimension_;
  std::vector<std::int64_t> ids_;  // member i's case id
  std::vector<double> values_;     // member i's vector at [i*dimension_, (i+1)*dimension_)
};

// Selected design (docs/model-equations.md section 6): the member whose vector divided
// component-wise by `reference` has the smallest Euclidean norm; ties go to the
// lowest case id. A reference component that is zero or not finite is taken
// as 1 (the ratio is undefined there; the component then counts unscaled).
// nullopt when the archive is empty or the reference has the wrong length.
std::optional<std::int64_t> select_closest_to_reference(const ParetoArchive& archive,
                                                        std::span<const double> reference);

// The Euclidean norm of x divided component by component by `reference` (a component that is
// 0 or not finite divides by 1): what select_closest_to_reference minimises.
double scaled_norm(std::span<const double> x, std::span<const double> reference);

}  // namespace vivfarm::results
