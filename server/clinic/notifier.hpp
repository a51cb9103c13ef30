#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "clinic/clinic_db.hpp"

// How the clinic tells a patient's other clients of a change (another screen's tuning, a recorded
// trial). The server's event stream implements it; the clinic knows nothing of how it is carried.

namespace legtune::server {

class Notifier {
 public:
  virtual ~Notifier() = default;
  /// Tells every client of `patient` that `event` happened, with its JSON data.
  virtual void tell(Id patient, const std::string& event, const nlohmann::json& data) = 0;
};

}  // namespace legtune::server
