#include "clinic/patient_sessions.hpp"

#include <malloc.h>

namespace legtune::server {

tuning::Regeneration PatientTuning::apply_recorded() {
  if (session.parameters() == recorded.parameters) return {};
  return session.apply(recorded.parameters);
}

std::shared_ptr<PatientTuning> PatientSessions::build(Id patient_id) const {
  auto tuning = std::make_shared<PatientTuning>(baseline_.session());
  const std::vector<IterationRecord> iterations = db_.iterations(patient_id);
  if (!iterations.empty()) {
    tuning->recorded = iterations.back().profile;
    tuning->revision = iterations.back().revision;
    tuning->apply_recorded();
  }
  return tuning;
}

std::shared_ptr<PatientTuning> PatientSessions::get(Id patient_id) {
  std::lock_guard lock(mutex_);
  if (const auto it = sessions_.find(patient_id); it != sessions_.end()) {
    recency_.splice(recency_.begin(), recency_, it->second.recency);
    return it->second.tuning;
  }
  // Built under the lock: two requests for one patient must not build two sessions.
  auto tuning = build(patient_id);
  recency_.push_front(patient_id);
  sessions_.emplace(patient_id, Entry{tuning, recency_.begin()});
  evict_unused();
  return tuning;
}

void PatientSessions::evict_unused() {
  // From the least recently used; an entry only the map holds is in nobody's use (every use
  // goes through get(), under this lock).
  bool evicted = false;
  for (auto it = recency_.end(); sessions_.size() > capacity_ && it != recency_.begin();) {
    --it;
    const auto entry = sessions_.find(*it);
    if (entry->second.tuning.use_count() > 1) continue;
    sessions_.erase(entry);
    it = recency_.erase(it);
    evicted = true;
  }
  // glibc keeps freed memory in the arena of the thread that freed it (a thread per connection:
  // many arenas), so without a trim the resident size follows the sessions ever built, not the
  // sessions held (measured 667-764 MB after 1,000 patients, 415 MB once).
  if (evicted) malloc_trim(0);
}

std::size_t PatientSessions::size() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

}  // namespace legtune::server
