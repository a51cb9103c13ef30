#pragma once
#include <filesystem>

#include "clinic/baseline.hpp"
#include "clinic/clinic_db.hpp"
#include "clinic/patient_sessions.hpp"
#include "http/event_hub.hpp"

// What the clinic's services work on: the records, the baseline, the patients' tuning sessions,
// the event hub (a patient's other clients are told of every change) and where exports go.

namespace legtune::server {

struct Clinic {
  ClinicDb& db;
  Baseline& baseline;
  PatientSessions& sessions;
  EventHub& hub;
  std::filesystem::path export_dir;
};

}  // namespace legtune::server
