#include "leg_library.hpp"

#include "legtune/core/error.hpp"

namespace legtune::sim {

namespace {

std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

LoadedLegLibrary::LoadedLegLibrary(const std::filesystem::path& package)
    : lock_(library_mutex()), package_(package.string()) {
  legtune_terminate();
  const int32_t status = legtune_load_model(package_.c_str());
  if (status != LEGTUNE_OK) {
    throw Error("virtual leg: the leg's library refused " + package_ + " (status " +
                std::to_string(status) + "): " + legtune_last_error());
  }
}

LoadedLegLibrary::~LoadedLegLibrary() {
  legtune_terminate();
}

void LoadedLegLibrary::restart() {
  legtune_reset();
}

void LoadedLegLibrary::save(const Checkpoint& what) {
  if (legtune_save_state() != LEGTUNE_OK)
    throw Error("virtual leg: the leg's library has no model");
  saved_ = what;
}

bool LoadedLegLibrary::restore(const Checkpoint& what) {
  return saved_ == what && legtune_restore_state() == LEGTUNE_OK;
}

LegtuneOutputs LoadedLegLibrary::step(const LegtuneInputs& inputs) {
  LegtuneOutputs out;
  legtune_step(&inputs, &out);
  return out;
}

}  // namespace legtune::sim
