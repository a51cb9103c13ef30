#pragma once
#include <filesystem>
#include <mutex>

#include "legtune_controller.h"

// The leg's own controller library (abi/, liblegtune_controller.so) as the virtual leg uses it:
// the exported package is loaded with legtune_load_model and stepped with legtune_step, exactly
// as on the leg. The library holds one controller for the whole process, so one LegLibrarySession
// at a time: it holds a process-wide lock for its lifetime. Private to src/sim.

namespace legtune::sim {

class LegLibrarySession {
 public:
  /// Starts a fresh controller (legtune_terminate, then legtune_load_model(package)). Throws
  /// legtune::Error with the library's message if the package does not load. The package is read
  /// and validated once per session; restart() gives each run its fresh controller.
  explicit LegLibrarySession(const std::filesystem::path& package);
  ~LegLibrarySession();
  LegLibrarySession(const LegLibrarySession&) = delete;
  LegLibrarySession& operator=(const LegLibrarySession&) = delete;

  /// The controller back to its state just after the load (legtune_reset): the previous run's
  /// state is gone, the package is not read again.
  void restart();
  LegtuneOutputs step(const LegtuneInputs& inputs);

 private:
  std::unique_lock<std::mutex> lock_;
  std::string package_;
};

}  // namespace legtune::sim
