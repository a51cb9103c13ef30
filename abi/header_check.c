/* Compiles the ABI header as C and pins the struct layout the leg's ctypes loop relies on (field
 * order, doubles first, then int32 fields), so a reordering breaks the build, not the leg. */
#include <stddef.h>

#include "legtune_controller.h"

_Static_assert(offsetof(LegtuneInputs, knee_angle_deg) == 0, "inputs layout");
_Static_assert(offsetof(LegtuneInputs, dt_s) == 9 * sizeof(double), "inputs layout");
_Static_assert(offsetof(LegtuneInputs, mode_request) == 10 * sizeof(double), "inputs layout");
_Static_assert(offsetof(LegtuneOutputs, phase) == 8 * sizeof(double), "outputs layout");
_Static_assert(offsetof(LegtuneOutputs, knee_mode) == 9 * sizeof(double), "outputs layout");
_Static_assert(offsetof(LegtuneOutputs, status_flags) == 9 * sizeof(double) + 8, "outputs layout");

int main(void) {
  LegtuneOutputs out;
  legtune_step(NULL, &out); /* no model: zero outputs, NO_MODEL bit */
  return out.status_flags != 0 && out.knee_torque_Nm == 0.0 ? 0 : 1;
}
