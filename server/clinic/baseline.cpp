#include "clinic/baseline.hpp"

#include <chrono>

#include "clinic/clinic_error.hpp"
#include "legtune/assess/plot_data.hpp"
#include "legtune/core/hash.hpp"
#include "legtune/data/load.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/package/builtin_device_settings.hpp"

namespace legtune::server {

using data::Dataset;
using data::kSyntheticLabel;
using data::load_dataset;

using nlohmann::json;

std::string_view to_string(Baseline::State state) {
  switch (state) {
    case Baseline::State::kLoading:
      return "loading";
    case Baseline::State::kFitting:
      return "fitting";
    case Baseline::State::kReady:
      return "ready";
    case Baseline::State::kFailed:
      return "failed";
  }
  return "failed";
}

assess::AssessSettings plot_settings() {
  assess::AssessSettings s;
  s.device = package::open_source_leg_device_settings();
  return s;
}

Baseline::~Baseline() {
  join();
}

void Baseline::join() {
  if (thread_.joinable()) thread_.join();
}

void Baseline::start(std::string data_spec, std::function<void()> on_change) {
  on_change_ = std::move(on_change);
  set_state(State::kLoading, 0.05, "loading the data set");
  thread_ = std::thread([this, spec = std::move(data_spec)] {
    try {
      prepare(spec);
    } catch (const std::exception& e) {
      set_state(State::kFailed, 1.0, e.what());
    }
  });
}

void Baseline::prepare(const std::string& data_spec) {
  data_ = std::make_unique<Dataset>(load_dataset(data_spec));
  {
    std::lock_guard lock(mutex_);
    data_json_ = {{"source", data_->source()}, {"synthetic", data_->synthetic()}};
    if (data_->synthetic()) data_json_["label"] = kSyntheticLabel;
  }
  set_state(State::kFitting, 0.4, "fitting the baseline model");
  const auto start = std::chrono::steady_clock::now();
  session_ = std::make_unique<tuning::TuningSession>(*data_);
  reference_ = assess::reference_kinematics(*data_, std::nullopt);
  plots_text_ =
      assess::plot_data_json(assess::run_open_loop(session_->model(), reference_, plot_settings()))
          .dump();
  plots_etag_ = "\"baseline-" + std::to_string(fnv1a64(plots_text_)) + "\"";
  {
    std::lock_guard lock(mutex_);
    fit_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  set_state(State::kReady, 1.0, "ready");
}

void Baseline::set_state(State state, double progress, std::string message) {
  {
    std::lock_guard lock(mutex_);
    progress_ = progress;
    message_ = std::move(message);
  }
  state_.store(state, std::memory_order_release);
  if (on_change_) on_change_();
}

json Baseline::status_json() const {
  std::lock_guard lock(mutex_);
  return {{"state", to_string(state())},
          {"progress", progress_},
          {"message", message_},
          {"data", data_json_},
          {"baseline_fit_ms", fit_ms_ ? json(*fit_ms_) : json(nullptr)}};
}

void Baseline::require_ready() const {
  const State s = state();
  if (s == State::kReady) return;
  std::lock_guard lock(mutex_);
  throw ClinicError(ClinicErrorKind::kUnavailable,
                    s == State::kFailed ? "the baseline model could not be prepared: " + message_
                                        : "the baseline model is not ready yet (" + message_ + ")",
                    "", NotReady{std::string(to_string(s)), progress_});
}

}  // namespace legtune::server
