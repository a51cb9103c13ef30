/* legtune_controller.h: the C ABI of liblegtune_controller.so, the legtune knee-ankle controller
 * shaped for the Open-Source Leg's compiled-controller loop (load the library, call
 * legtune_initialize() once, legtune_step(&inputs, &outputs) every tick, legtune_terminate() at
 * the end). Units are in the field names; angles follow legtune's conventions (knee flexion +,
 * ankle dorsiflexion +, global thigh angle flexion + from vertical); load is + when the leg bears
 * weight. The package's user mass scales the per-kg model to the absolute values below.
 * See docs/controller.md. */
#ifndef LEGTUNE_CONTROLLER_H
#define LEGTUNE_CONTROLLER_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define LEGTUNE_API __attribute__((visibility("default")))
#else
#define LEGTUNE_API
#endif

typedef struct LegtuneInputs {
  double knee_angle_deg;
  double ankle_angle_deg;
  double knee_velocity_deg_s;
  double ankle_velocity_deg_s;
  double thigh_angle_deg;
  double thigh_velocity_deg_s;
  double load_N;
  double speed_mps;     /* clamped to the trained range */
  double incline_deg;   /* clamped to the trained range */
  double dt_s;          /* time since the previous tick */
  int32_t mode_request; /* 0 walk, 1 sit-stand */
} LegtuneInputs;

typedef struct LegtuneOutputs {
  double knee_stiffness_Nm_per_rad;
  double knee_damping_Nms_per_rad;
  double knee_equilibrium_deg;
  double knee_torque_Nm;
  double ankle_stiffness_Nm_per_rad;
  double ankle_damping_Nms_per_rad;
  double ankle_equilibrium_deg;
  double ankle_torque_Nm;
  double phase;      /* walking phase [0, 1), or the sit-stand phase in sit-stand mode */
  int32_t knee_mode; /* 0 stance, 1 swing, 2 sit-stand, 3 safe (damping only) */
  int32_t ankle_mode;
  int32_t status_flags; /* 0 = all well; else an OR of the LEGTUNE_STATUS_* bits below */
} LegtuneOutputs;

/* Bits of LegtuneOutputs.status_flags. A fault (LEGTUNE_STATUS_FAULT_MASK) means a joint is or was
 * just put in damping-only safe mode; the other bits inform. */
enum {
  LEGTUNE_STATUS_KNEE_INPUT_INVALID = 1 << 0,   /* knee angle/velocity NaN, Inf or out of range */
  LEGTUNE_STATUS_ANKLE_INPUT_INVALID = 1 << 1,  /* ankle angle/velocity NaN, Inf or out of range */
  LEGTUNE_STATUS_SHARED_INPUT_INVALID = 1 << 2, /* thigh, load, speed, incline or dt invalid */
  LEGTUNE_STATUS_INPUT_STALE = 1 << 3,          /* dt above the stale-input timeout */
  LEGTUNE_STATUS_SENSOR_INCONSISTENT = 1 << 4,  /* an angle disagrees with its velocity */
  LEGTUNE_STATUS_KNEE_SAFE = 1 << 5,            /* the knee is in safe mode */
  LEGTUNE_STATUS_ANKLE_SAFE = 1 << 6,           /* the ankle is in safe mode */
  LEGTUNE_STATUS_TASK_CLAMPED = 1 << 7,         /* speed or incline clamped to the trained range */
  LEGTUNE_STATUS_PHASE_FALLBACK = 1 << 8,       /* time-based phase (thigh portrait not trusted) */
  LEGTUNE_STATUS_TORQUE_LIMITED = 1 << 9,       /* a torque reached its limit */
  LEGTUNE_STATUS_PARAMETER_LIMITED = 1 << 10,   /* a stiffness or damping reached its limit */
  LEGTUNE_STATUS_MODEL_RAMPING = 1 << 11,       /* ramping to a new model or out of safe mode */
  LEGTUNE_STATUS_MODE_CHANGE_PENDING = 1 << 12, /* walk <-> sit-stand waits for quiet standing */
  LEGTUNE_STATUS_BAD_MODE_REQUEST = 1 << 13,    /* mode_request neither 0 nor 1 (ignored) */
  LEGTUNE_STATUS_NO_MODEL = 1 << 14,            /* no model loaded: zero outputs */
  LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE = 1 << 15, /* mode_request names an activity the model does
                                                    not hold (fitted without its data): refused,
                                                    the leg stays in its current activity */
  LEGTUNE_STATUS_FAULT_MASK = LEGTUNE_STATUS_KNEE_INPUT_INVALID |
                              LEGTUNE_STATUS_ANKLE_INPUT_INVALID |
                              LEGTUNE_STATUS_SHARED_INPUT_INVALID | LEGTUNE_STATUS_INPUT_STALE |
                              LEGTUNE_STATUS_SENSOR_INCONSISTENT
};

/* Bits returned by legtune_model_activities. */
enum { LEGTUNE_ACTIVITY_WALK = 1, LEGTUNE_ACTIVITY_SIT_STAND = 2 };

/* Values of LegtuneInputs.mode_request and LegtuneOutputs.knee_mode / ankle_mode. */
enum { LEGTUNE_REQUEST_WALK = 0, LEGTUNE_REQUEST_SIT_STAND = 1 };
enum {
  LEGTUNE_MODE_STANCE = 0,
  LEGTUNE_MODE_SWING = 1,
  LEGTUNE_MODE_SIT_STAND = 2,
  LEGTUNE_MODE_SAFE = 3 /* damping only */
};

/* Status codes of legtune_initialize and legtune_load_model. */
enum {
  LEGTUNE_OK = 0,
  LEGTUNE_ERROR_NO_MODEL_PATH = 1, /* LEGTUNE_MODEL unset or the path is NULL/empty */
  LEGTUNE_ERROR_READ = 2,          /* the package's model.bin cannot be read */
  LEGTUNE_ERROR_CORRUPT = 3,       /* header, size or CRC-32 check failed, or the package's
                                      manifest.json disagrees with its model.bin */
  LEGTUNE_ERROR_INVALID = 4,       /* the model decoded but failed validation */
  LEGTUNE_ERROR_BUSY = 5,          /* another load is being handed over right now: retry */
  LEGTUNE_ERROR_NO_MODEL = 6,      /* legtune_save_state: no model is loaded */
  LEGTUNE_ERROR_NO_STATE = 7       /* legtune_restore_state: no checkpoint since the last load */
};

/* Loads the package named by the environment variable LEGTUNE_MODEL (a package directory or its
 * model.bin; the manifest beside model.bin, required in a directory, must agree with it). Without a model, legtune_step outputs zeros with the NO_MODEL status bit. */
LEGTUNE_API int32_t legtune_initialize(void);
/* Loads, validates and hands over a new package; usable while legtune_step runs in another
 * thread: the swap happens between ticks, and the parameters ramp to the new model. */
LEGTUNE_API int32_t legtune_load_model(const char* path);
/* One control tick: real-time safe (no allocation, no locks, no exceptions). */
LEGTUNE_API void legtune_step(const LegtuneInputs* inputs, LegtuneOutputs* outputs);
/* Releases everything; legtune_step must not be running. */
LEGTUNE_API void legtune_terminate(void);
/* The running controller back to its state just after its model was loaded (safe mode, then the
 * ramp in; phase estimate and fault timers cleared), keeping the model; legtune_step must not be
 * running. A restart without re-reading and re-validating the package. No-op without a model. */
LEGTUNE_API void legtune_reset(void);
/* A checkpoint of the running controller's tick state (phase estimate, modes, blends, fault
 * timers; not the model), one at a time: legtune_restore_state puts it back, and the controller
 * then continues bit for bit as it did from the checkpoint. For simulations that run several
 * closed loops from one warm-up (legtune's virtual leg); legtune_step must not be running. A load
 * or legtune_terminate discards the checkpoint. legtune_save_state returns LEGTUNE_OK, or
 * LEGTUNE_ERROR_NO_MODEL without a model; legtune_restore_state LEGTUNE_OK, or
 * LEGTUNE_ERROR_NO_STATE without a checkpoint (the controller is then unchanged). */
LEGTUNE_API int32_t legtune_save_state(void);
LEGTUNE_API int32_t legtune_restore_state(void);
/* The activities of the last model loaded (an OR of LEGTUNE_ACTIVITY_* bits; 0 without a model):
 * a model fitted from walking data alone has no sit-stand, and a sit-stand request then sets
 * LEGTUNE_STATUS_ACTIVITY_UNAVAILABLE instead of switching. */
LEGTUNE_API int32_t legtune_model_activities(void);
/* The last load error as text ("" if none). Valid until the next load. */
LEGTUNE_API const char* legtune_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* LEGTUNE_CONTROLLER_H */
