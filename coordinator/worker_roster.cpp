#include "coordinator/worker_roster.hpp"

#include <utility>

namespace vivfarm::coordinator {

void WorkerRoster::enqueue(const WorkerId& id, WorkerEntry& entry) {
  if (entry.queued || entry.credit <= 0) return;
  entry.queued = true;
  turns_.push_back(id);
}

void WorkerRoster::ready(const WorkerId& id, std::string name, int jobs, int credit, TimeMs now,
                         std::uint64_t instance) {
  WorkerEntry& entry = workers_[id];
  entry.name = std::move(name);
  entry.instance = instance;
  entry.jobs = jobs;
  entry.credit = credit;
  entry.last_heard = now;
  enqueue(id, entry);
}

const WorkerEntry* WorkerRoster::find(const WorkerId& id) const {
  auto it = workers_.find(id);
  return it == workers_.end() ? nullptr : &it->second;
}

void WorkerRoster::heard(const WorkerId& id, TimeMs now) {
  auto it = workers_.find(id);
  if (it != workers_.end()) it->second.last_heard = now;
}

void WorkerRoster::excuse(TimeMs ms) {
  for (auto& [id, entry] : workers_) entry.last_heard += ms;
}

std::optional<WorkerId> WorkerRoster::other_with_instance(const WorkerId& id, std::uint64_t instance) const {
  if (instance == 0) return std::nullopt;
  for (const auto& [other, entry] : workers_)
    if (other != id && entry.instance == instance) return other;
  return std::nullopt;
}

void WorkerRoster::add_credit(const WorkerId& id, int cases) {
  auto it = workers_.find(id);
  if (it == workers_.end() || cases <= 0) return;
  it->second.credit += cases;
  enqueue(id, it->second);
}

std::optional<WorkerId> WorkerRoster::next_turn() {
  while (!turns_.empty()) {
    WorkerId id = std::move(turns_.front());
    turns_.pop_front();
    auto it = workers_.find(id);
    if (it == workers_.end()) continue;  // removed while queued
    it->second.queued = false;
    if (it->second.credit > 0) return id;
  }
  return std::nullopt;
}

void WorkerRoster::spend(const WorkerId& id, std::int64_t case_id) {
  auto it = workers_.find(id);
  if (it == workers_.end()) return;
  --it->second.credit;
  it->second.leases.insert(case_id);
  enqueue(id, it->second);
}

void WorkerRoster::release(const WorkerId& id, std::int64_t case_id) {
  auto it = workers_.find(id);
  if (it != workers_.end()) it->second.leases.erase(case_id);
}

void WorkerRoster::hold(const WorkerId& id, std::int64_t case_id) {
  auto it = workers_.find(id);
  if (it != workers_.end()) it->second.leases.insert(case_id);
}

std::vector<WorkerId> WorkerRoster::silent_since(TimeMs cutoff) const {
  std::vector<WorkerId> out;
  for (const auto& [id, entry] : workers_) {
    if (entry.last_heard < cutoff) out.push_back(id);
  }
  return out;
}

std::set<std::int64_t> WorkerRoster::remove(const WorkerId& id) {
  auto it = workers_.find(id);
  if (it == workers_.end()) return {};
  std::set<std::int64_t> leases = std::move(it->second.leases);
  workers_.erase(it);
  return leases;
}

int WorkerRoster::total_jobs() const {
  int jobs = 0;
  for (const auto& [id, entry] : workers_) jobs += entry.jobs;
  return jobs;
}

std::vector<WorkerId> WorkerRoster::ids() const {
  std::vector<WorkerId> out;
  out.reserve(workers_.size());
  for (const auto& [id, entry] : workers_) out.push_back(id);
  return out;
}

}  // namespace vivfarm::coordinator
