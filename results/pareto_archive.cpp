#include "results/pareto_archive.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vivfarm::results {
namespace {

// Whether a <= b everywhere and whether b <= a everywhere; a dominates b iff
// the first holds and the second does not. Stops as soon as neither can hold
// (a trade-off), which is the common case on a large front.
struct Comparison {
  bool a_le_b = true;
  bool b_le_a = true;
  bool a_dominates() const { return a_le_b && !b_le_a; }
  bool b_dominates() const { return b_le_a && !a_le_b; }
};

Comparison compare(const double* a, const double* b, std::size_t n) {
  Comparison c;
  for (std::size_t k = 0; k < n; ++k) {
    if (a[k] < b[k]) {
      c.b_le_a = false;
      if (!c.a_le_b) break;
    } else if (b[k] < a[k]) {
      c.a_le_b = false;
      if (!c.b_le_a) break;
    }
  }
  return c;
}

bool all_finite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

bool dominates(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) return false;
  Comparison c = compare(a.data(), b.data(), a.size());
  return c.a_dominates();
}

ParetoArchive::ParetoArchive(std::size_t dimension) : dimension_(dimension) {}

std::span<const double> ParetoArchive::objectives_at(std::size_t index) const {
  return {values_.data() + index * dimension_, dimension_};
}

bool ParetoArchive::contains(std::int64_t case_id) const {
  return std::find(ids_.begin(), ids_.end(), case_id) != ids_.end();
}

ParetoInsertOutcome ParetoArchive::insert(std::int64_t case_id, std::span<const double> objectives) {
  ParetoInsertOutcome outcome;
  if (objectives.size() != dimension_ || !all_finite(objectives)) return outcome;
  const double* x = objectives.data();
  std::vector<std::size_t> dominated;  // member indices the new vector dominates
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] == case_id) return outcome;
    Comparison c = compare(values_.data() + i * dimension_, x, dimension_);
    // A member dominating x: x stays out. Since the members are mutually
    // non-dominated, x cannot then dominate any member (transitivity), so
    // nothing collected so far needs undoing.
    if (c.a_dominates()) return outcome;
    if (c.b_dominates()) dominated.push_back(i);
  }
  outcome.entered = true;
  // Remove from the back so that earlier indices stay valid.
  for (auto it = dominated.rbegin(); it != dominated.rend(); ++it) {
    outcome.evicted.push_back(ids_[*it]);
    remove_at(*it);
  }
  std::sort(outcome.evicted.begin(), outcome.evicted.end());
  ids_.push_back(case_id);
  values_.insert(values_.end(), objectives.begin(), objectives.end());
  return outcome;
}

void ParetoArchive::remove_at(std::size_t index) {
  const std::size_t last = ids_.size() - 1;
  if (index != last) {
    ids_[index] = ids_[last];
    std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(last * dimension_), dimension_,
                values_.begin() + static_cast<std::ptrdiff_t>(index * dimension_));
  }
  ids_.pop_back();
  values_.resize(last * dimension_);
}

std::vector<std::int64_t> ParetoArchive::case_ids() const {
  std::vector<std::int64_t> ids = ids_;
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<ParetoMember> ParetoArchive::members() const {
  std::vector<std::size_t> order(ids_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids_[a] < ids_[b]; });
  std::vector<ParetoMember> out;
  out.reserve(order.size());
  for (std::size_t i : order) {
    auto r = objectives_at(i);
    out.push_back({ids_[i], std::vector<double>(r.begin(), r.end())});
  }
  return out;
}

std::optional<std::vector<double>> ParetoArchive::objectives_of(std::int64_t case_id) const {
  auto it = std::find(ids_.begin(), ids_.end(), case_id);
  if (it == ids_.end()) return std::nullopt;
  auto r = objectives_at(static_cast<std::size_t>(it - ids_.begin()));
  return std::vector<double>(r.begin(), r.end());
}

namespace {
double scaled_norm2(std::span<const double> x, std::span<const double> reference) {
  double norm2 = 0.0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const double ref = reference[k];
    const double scale = (std::isfinite(ref) && ref != 0.0) ? ref : 1.0;
    const double ratio = x[k] / scale;
    norm2 += ratio * ratio;
  }
  return norm2;
}
}  // namespace

double scaled_norm(std::span<const double> x, std::span<const double> reference) {
  return std::sqrt(scaled_norm2(x, reference));
}

std::optional<std::int64_t> select_closest_to_reference(const ParetoArchive& archive,
                                                        std::span<const double> reference) {
  if (archive.empty() || reference.size() != archive.dimension()) return std::nullopt;
  std::optional<std::int64_t> best;
  double best_norm2 = 0.0;
  for (std::size_t i = 0; i < archive.size(); ++i) {
    const double norm2 = scaled_norm2(archive.objectives_at(i), reference);
    const std::int64_t id = archive.id_at(i);
    if (!best || norm2 < best_norm2 || (norm2 == best_norm2 && id < *best)) {
      best = id;
      best_norm2 = norm2;
    }
  }
  return best;
}

}  // namespace vivfarm::results
