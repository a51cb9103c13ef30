#pragma once
// cpp-httplib, for the server, its tests and benchmarks. httplib.h includes <resolv.h>, whose
// `_res` macro (the resolver's global state) breaks Eigen's headers included after it (`Scalar*
// _res` parameters): undefine it; nothing here uses the resolver's state.
#include <httplib.h>
#undef _res
