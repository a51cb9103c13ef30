#include "leg_library.hpp"

#include "legtune/core/error.hpp"

namespace legtune::sim {

namespace {

std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

LegLibrarySession::LegLibrarySession(const std::filesystem::path& package)
    : lock_(library_mutex()), package_(package.string()) {
  legtune_terminate();
  const int32_t status = legtune_load_model(package_.c_str());
  if (status != LEGTUNE_OK) {
    throw Error("virtual leg: the leg's library refused " + package_ + " (status " +
                std::to_string(status) + "): " + legtune_last_error());
  }
}

LegLibrarySession::~LegLibrarySession() {
  legtune_terminate();
}

void LegLibrarySession::restart() {
  legtune_reset();
}

void LegLibrarySession::save(const Checkpoint& what) {
  if (legtune_save_state() != LEGTUNE_OK)
    throw Error("virtual leg: the leg's library has no model");
  saved_ = what;
}

bool LegLibrarySession::restore(const Checkpoint& what) {
  return saved_ == what && legtune_restore_state() == LEGTUNE_OK;
}

LegtuneOutputs LegLibrarySession::step(const LegtuneInputs& inputs) {
  LegtuneOutputs out;
  legtune_step(&inputs, &out);
  return out;
}

}  // namespace legtune::sim
