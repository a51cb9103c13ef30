#pragma once
#include <list>
#include <map>
#include <memory>
#include <mutex>

#include "clinic/baseline.hpp"
#include "clinic/clinic_db.hpp"
#include "legtune/tuning/profile.hpp"
#include "legtune/tuning/session.hpp"

// One TuningSession per patient, in memory, for at most `capacity` patients (each is a copy of
// the baseline session, about 11 MB with the synthetic data set). A patient's session starts as a
// copy of the baseline session and is brought to the patient's latest recorded parameters, so it
// is rebuilt from the clinic records on first use, after a restart or after eviction: the least
// recently used session nobody is using is dropped when a new one would exceed the capacity.
// Every use locks the patient's mutex: requests on one patient are serialized, different patients
// run in parallel. A session in use is never evicted (a second copy would have a mutex of its
// own), so the capacity is exceeded only while more patients than it are in use at once.

namespace legtune::server {

struct PatientTuning {
  std::mutex mutex;
  tuning::TuningSession session;
  tuning::Profile recorded;  ///< the parameters of the latest iteration (or the baseline's)
  int revision = 0;          ///< the latest iteration's revision (0: none)

  explicit PatientTuning(const tuning::TuningSession& baseline) : session(baseline) {}
  /// Applies the recorded parameters if a preview or a trial export left others applied.
  tuning::Regeneration apply_recorded();
};

class PatientSessions {
 public:
  static constexpr std::size_t kDefaultCapacity = 32;

  PatientSessions(ClinicDb& db, const Baseline& baseline, std::size_t capacity = kDefaultCapacity)
      : db_(db), baseline_(baseline), capacity_(capacity) {}

  /// The patient's session (built on first use, or rebuilt after eviction). The baseline must be
  /// ready.
  std::shared_ptr<PatientTuning> get(Id patient_id);
  /// Sessions held in memory now.
  std::size_t size() const;

 private:
  struct Entry {
    std::shared_ptr<PatientTuning> tuning;
    std::list<Id>::iterator recency;
  };
  std::shared_ptr<PatientTuning> build(Id patient_id) const;
  void evict_unused();

  ClinicDb& db_;
  const Baseline& baseline_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<Id, Entry> sessions_;
  std::list<Id> recency_;  ///< most recently used first
};

}  // namespace legtune::server
