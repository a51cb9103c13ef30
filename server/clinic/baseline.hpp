#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "legtune/assess/open_loop.hpp"
#include "legtune/data/dataset.hpp"
#include "legtune/tuning/session.hpp"

// The data set and the fitted baseline (untuned) model, prepared on a background thread while the
// server already answers: loading → fitting → ready (or failed). Once ready everything here is
// immutable, so request threads read it without locks; each patient's TuningSession starts as a
// copy of the baseline session.

namespace legtune::server {

class Baseline {
 public:
  enum class State { kLoading, kFitting, kReady, kFailed };

  Baseline() = default;
  ~Baseline();
  Baseline(const Baseline&) = delete;
  Baseline& operator=(const Baseline&) = delete;

  /// Starts the background preparation; `on_change` is called (from that thread) on every state
  /// change, e.g. to push a status event.
  void start(std::string data_spec, std::function<void()> on_change);
  void join();

  State state() const { return state_.load(std::memory_order_acquire); }
  /// The /api/status object.
  nlohmann::json status_json() const;
  /// Throws an unavailable ClinicError (its state and progress) unless ready.
  void require_ready() const;

  // Only once ready:
  const data::Dataset& data() const { return *data_; }
  const tuning::TuningSession& session() const { return *session_; }
  const std::vector<assess::ReferenceTask>& reference() const { return reference_; }
  /// The baseline's plot data, serialized once, and its ETag.
  const std::string& plots_text() const { return plots_text_; }
  const std::string& plots_etag() const { return plots_etag_; }

 private:
  void prepare(const std::string& data_spec);
  void set_state(State state, double progress, std::string message);

  std::atomic<State> state_{State::kLoading};
  mutable std::mutex mutex_;  ///< guards the progress fields below
  double progress_ = 0.0;
  std::string message_ = "starting";
  nlohmann::json data_json_ = nullptr;
  std::optional<double> fit_ms_;

  std::unique_ptr<data::Dataset> data_;
  std::unique_ptr<tuning::TuningSession> session_;
  std::vector<assess::ReferenceTask> reference_;
  std::string plots_text_, plots_etag_;
  std::function<void()> on_change_;
  std::thread thread_;
};

std::string_view to_string(Baseline::State state);

/// The open-loop plots run the controller's law with the device settings the interface exports
/// packages with: the Open-Source Leg's (io/builtin_device_settings.hpp).
assess::AssessSettings plot_settings();

}  // namespace legtune::server
