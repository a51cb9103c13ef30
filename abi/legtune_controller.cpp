// liblegtune_controller.so: the C ABI over legtune::control::Controller. The C calling convention
// has no object to hold state, so this file keeps the library's one instance; it is created by
// legtune_initialize / legtune_load_model and destroyed by legtune_terminate.
#include "legtune_controller.h"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "legtune/control/controller.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/units.hpp"
#include "legtune/package/controller_package.hpp"
#include "legtune/package/json_input.hpp"

namespace {

namespace package = legtune::package;
using legtune::rad_to_deg;
using legtune::control::bit;
using legtune::control::Controller;
using legtune::control::ControllerInputs;
using legtune::control::ControllerModel;
using legtune::control::ControllerOutputs;
using legtune::control::decode_model;
using legtune::control::DecodeResult;
using legtune::control::DecodeStatus;
using legtune::control::JointCommand;
using legtune::control::JointMode;
using legtune::control::kFaultMask;
using legtune::control::ModeRequest;
using legtune::control::OfferStatus;
using legtune::control::StatusFlag;

// The C header's constants are the C++ enums' values (a C caller cannot include the C++ header).
static_assert(LEGTUNE_STATUS_KNEE_INPUT_INVALID == bit(StatusFlag::kKneeInputInvalid));
static_assert(LEGTUNE_STATUS_ANKLE_INPUT_INVALID == bit(StatusFlag::kAnkleInputInvalid));
static_assert(LEGTUNE_STATUS_SHARED_INPUT_INVALID == bit(StatusFlag::kSharedInputInvalid));
static_assert(LEGTUNE_STATUS_INPUT_STALE == bit(StatusFlag::kInputStale));
static_assert(LEGTUNE_STATUS_SENSOR_INCONSISTENT == bit(StatusFlag::kSensorInconsistent));
static_assert(LEGTUNE_STATUS_KNEE_SAFE == bit(StatusFlag::kKneeSafe));
static_assert(LEGTUNE_STATUS_ANKLE_SAFE == bit(StatusFlag::kAnkleSafe));
static_assert(LEGTUNE_STATUS_TASK_CLAMPED == bit(StatusFlag::kTaskClamped));
static_assert(LEGTUNE_STATUS_PHASE_FALLBACK == bit(StatusFlag::kPhaseFallback));
static_assert(LEGTUNE_STATUS_TORQUE_LIMITED == bit(StatusFlag::kTorqueLimited));
static_assert(LEGTUNE_STATUS_PARAMETER_LIMITED == bit(StatusFlag::kParameterLimited));
static_assert(LEGTUNE_STATUS_MODEL_RAMPING == bit(StatusFlag::kModelRamping));
static_assert(LEGTUNE_STATUS_MODE_CHANGE_PENDING == bit(StatusFlag::kModeChangePending));
static_assert(LEGTUNE_STATUS_BAD_MODE_REQUEST == bit(StatusFlag::kBadModeRequest));
static_assert(LEGTUNE_STATUS_NO_MODEL == bit(StatusFlag::kNoModel));
static_assert(LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE == bit(StatusFlag::kActivityUnavailable));
static_assert(LEGTUNE_STATUS_FAULT_MASK == kFaultMask);
static_assert(LEGTUNE_REQUEST_WALK == static_cast<int>(ModeRequest::kWalk));
static_assert(LEGTUNE_REQUEST_SIT_STAND == static_cast<int>(ModeRequest::kSitStand));
static_assert(LEGTUNE_MODE_STANCE == static_cast<int>(JointMode::kStance));
static_assert(LEGTUNE_MODE_SWING == static_cast<int>(JointMode::kSwing));
static_assert(LEGTUNE_MODE_SIT_STAND == static_cast<int>(JointMode::kSitStand));
static_assert(LEGTUNE_MODE_SAFE == static_cast<int>(JointMode::kSafe));

struct Library {
  std::atomic<Controller*> controller{nullptr};
  std::mutex load_mutex;  // serializes loads (never taken by legtune_step)
  std::string last_error;
  std::atomic<int32_t> activities{0};  // LEGTUNE_ACTIVITY_* of the last model loaded
  // legtune_save_state's checkpoint (under load_mutex); a load or terminate discards it.
  Controller::TickState saved_state;
  bool has_saved_state = false;
};

int32_t activity_bits(const ControllerModel& m) {
  return (m.activities.walking ? LEGTUNE_ACTIVITY_WALK : 0) |
         (m.activities.sit_stand ? LEGTUNE_ACTIVITY_SIT_STAND : 0);
}

Library& library() {
  static Library lib;
  return lib;
}

int32_t load_locked(Library& lib, const char* path) {
  lib.has_saved_state = false;
  if (path == nullptr || *path == '\0') {
    lib.last_error = "no model path (set LEGTUNE_MODEL to a package directory)";
    return LEGTUNE_ERROR_NO_MODEL_PATH;
  }
  std::filesystem::path file = path;
  std::error_code ec;
  const bool package_dir = std::filesystem::is_directory(file, ec);
  if (package_dir) file /= package::kPackageModelFile;
  // model.bin and the manifest beside it read as one (through one handle on the directory): a
  // hot reload during an export never sees the two files of different exports.
  std::vector<std::uint8_t> bytes;
  package::PackageFiles files;
  try {
    const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
    files = package::read_package_files(dir, file.filename().string(), /*manifest_required=*/false);
    bytes.assign(files.model.begin(), files.model.end());
  } catch (const std::exception& e) {
    lib.last_error = e.what();
    return LEGTUNE_ERROR_READ;
  }
  auto model = std::make_unique<ControllerModel>();
  const DecodeResult r = decode_model(bytes, *model);
  if (r.status == DecodeStatus::kInvalidModel) {
    lib.last_error = file.string() + ": " + describe(r.issue);  // the validator's one message
    return LEGTUNE_ERROR_INVALID;
  }
  if (!r.ok()) {
    lib.last_error = file.string() + ": " + describe(r.status);
    return LEGTUNE_ERROR_CORRUPT;
  }
  // The manifest is what the clinic saw and signed off (mass, limits): a package whose manifest
  // promises something else than model.bin holds is not loaded. A bare model.bin (firmware) has
  // only its own header and CRC; one inside a package directory is always checked.
  const std::filesystem::path manifest = file.parent_path() / package::kPackageManifestFile;
  if (package_dir && !files.manifest) {
    lib.last_error = manifest.string() + ": cannot read " +
                     std::string(package::kPackageManifestFileKind.name) + ": the package has none";
    return LEGTUNE_ERROR_CORRUPT;
  }
  if (files.manifest) {
    try {
      package::verify_package_manifest(package::parse_json(*files.manifest, manifest.string()),
                                       *model, r.payload_crc32, bytes.size(), manifest.string());
    } catch (const std::exception& e) {
      lib.last_error = e.what();
      return LEGTUNE_ERROR_CORRUPT;
    }
  }
  Controller* running = lib.controller.load(std::memory_order_acquire);
  if (running == nullptr) {
    lib.controller.store(new Controller(*model), std::memory_order_release);
    lib.activities.store(activity_bits(*model));
    return LEGTUNE_OK;
  }
  switch (running->offer_model(*model)) {
    case OfferStatus::kAccepted:
      lib.activities.store(activity_bits(*model));
      return LEGTUNE_OK;
    case OfferStatus::kInvalid:
      lib.last_error = describe(running->last_offer_issue());
      return LEGTUNE_ERROR_INVALID;
    case OfferStatus::kBusy:
      lib.last_error = "another model is being handed over";
      return LEGTUNE_ERROR_BUSY;
  }
  return LEGTUNE_ERROR_INVALID;
}

/// No exception may cross the C boundary: anything unexpected (bad_alloc) becomes a status.
int32_t load(const char* path) noexcept {
  Library& lib = library();
  std::lock_guard<std::mutex> lock(lib.load_mutex);
  try {
    lib.last_error.clear();
    return load_locked(lib, path);
  } catch (const std::exception& e) {
    lib.last_error = e.what();
  } catch (...) {
    lib.last_error = "unknown error";
  }
  return LEGTUNE_ERROR_READ;
}

ControllerInputs to_controller(const LegtuneInputs& in) noexcept {
  return inputs_from_degrees(in, static_cast<ModeRequest>(in.mode_request));
}

}  // namespace

extern "C" {

int32_t legtune_initialize(void) {
  return load(std::getenv("LEGTUNE_MODEL"));
}

int32_t legtune_load_model(const char* path) {
  return load(path);
}

void legtune_step(const LegtuneInputs* inputs, LegtuneOutputs* outputs) {
  if (outputs == nullptr) return;
  *outputs = LegtuneOutputs{};
  Controller* c = library().controller.load(std::memory_order_acquire);
  if (inputs == nullptr || c == nullptr) {
    outputs->knee_mode = outputs->ankle_mode = static_cast<int32_t>(JointMode::kSafe);
    outputs->status_flags = static_cast<int32_t>(bit(StatusFlag::kNoModel));
    return;
  }
  ControllerOutputs o;
  c->step(to_controller(*inputs), o);
  const JointCommand& k = o.joints[0];
  const JointCommand& a = o.joints[1];
  outputs->knee_stiffness_Nm_per_rad = k.stiffness_Nm_per_rad;
  outputs->knee_damping_Nms_per_rad = k.damping_Nms_per_rad;
  outputs->knee_equilibrium_deg = rad_to_deg(k.equilibrium_rad);
  outputs->knee_torque_Nm = k.torque_Nm;
  outputs->ankle_stiffness_Nm_per_rad = a.stiffness_Nm_per_rad;
  outputs->ankle_damping_Nms_per_rad = a.damping_Nms_per_rad;
  outputs->ankle_equilibrium_deg = rad_to_deg(a.equilibrium_rad);
  outputs->ankle_torque_Nm = a.torque_Nm;
  outputs->phase = o.phase;
  outputs->knee_mode = static_cast<int32_t>(k.mode);
  outputs->ankle_mode = static_cast<int32_t>(a.mode);
  outputs->status_flags = static_cast<int32_t>(o.status_flags);
}

void legtune_terminate(void) {
  Library& lib = library();
  std::lock_guard<std::mutex> lock(lib.load_mutex);
  delete lib.controller.exchange(nullptr, std::memory_order_acq_rel);
  lib.activities.store(0);
  lib.has_saved_state = false;
}

void legtune_reset(void) {
  Library& lib = library();
  std::lock_guard<std::mutex> lock(lib.load_mutex);
  Controller* c = lib.controller.load(std::memory_order_acquire);
  if (c != nullptr) c->reset();
}

int32_t legtune_save_state(void) {
  Library& lib = library();
  std::lock_guard<std::mutex> lock(lib.load_mutex);
  const Controller* c = lib.controller.load(std::memory_order_acquire);
  if (c == nullptr) return LEGTUNE_ERROR_NO_MODEL;
  lib.saved_state = c->tick_state();
  lib.has_saved_state = true;
  return LEGTUNE_OK;
}

int32_t legtune_restore_state(void) {
  Library& lib = library();
  std::lock_guard<std::mutex> lock(lib.load_mutex);
  Controller* c = lib.controller.load(std::memory_order_acquire);
  if (c == nullptr || !lib.has_saved_state) return LEGTUNE_ERROR_NO_STATE;
  c->restore_tick_state(lib.saved_state);
  return LEGTUNE_OK;
}

int32_t legtune_model_activities(void) {
  return library().activities.load();
}

const char* legtune_last_error(void) {
  return library().last_error.c_str();
}

}  // extern "C"
