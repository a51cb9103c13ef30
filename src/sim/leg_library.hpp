#pragma once
#include <filesystem>
#include <mutex>

#include "legtune_controller.h"

// The leg's own controller library (abi/, liblegtune_controller.so) as the virtual leg uses it:
// the exported package is loaded with legtune_load_model and stepped with legtune_step, exactly
// as on the leg. The library holds one controller for the whole process, so one LoadedLegLibrary
// at a time: it holds a process-wide lock for its lifetime. Private to src/sim.

namespace legtune::sim {

class LoadedLegLibrary {
 public:
  /// Starts a fresh controller (legtune_terminate, then legtune_load_model(package)). Throws
  /// legtune::Error with the library's message if the package does not load. The package is read
  /// and validated once per load; restart() gives each run its fresh controller.
  explicit LoadedLegLibrary(const std::filesystem::path& package);
  ~LoadedLegLibrary();
  LoadedLegLibrary(const LoadedLegLibrary&) = delete;
  LoadedLegLibrary& operator=(const LoadedLegLibrary&) = delete;

  /// The controller back to its state just after the load (legtune_reset): the previous run's
  /// state is gone, the package is not read again.
  void restart();
  LegtuneOutputs step(const LegtuneInputs& inputs);

  /// What a checkpoint is of: a warm-up (its stride, mass and gravity) and the ticks done.
  struct Checkpoint {
    const void* stride = nullptr;
    double mass_kg = 0.0, gravity = 0.0;
    long ticks = -1;
    bool operator==(const Checkpoint&) const = default;
  };
  /// Saves the controller's tick state as `what` (legtune_save_state; one at a time).
  void save(const Checkpoint& what);
  /// Puts the controller back to the saved state if it is `what`'s (legtune_restore_state).
  bool restore(const Checkpoint& what);
  bool holds(const Checkpoint& what) const { return saved_ == what; }

 private:
  std::unique_lock<std::mutex> lock_;
  std::string package_;
  Checkpoint saved_;
};

}  // namespace legtune::sim
