#pragma once
#include <filesystem>

#include "clinic/baseline.hpp"
#include "clinic/clinic_db.hpp"
#include "clinic/notifier.hpp"
#include "clinic/patient_sessions.hpp"

// What the clinic's services work on: the records, the baseline, the patients' tuning sessions,
// the notifier (a patient's other clients are told of every change) and where exports go.

namespace legtune::server {

struct Clinic {
  ClinicDb& db;
  Baseline& baseline;
  PatientSessions& sessions;
  Notifier& notifier;
  std::filesystem::path export_dir;
};

}  // namespace legtune::server
