#pragma once
#include "clinic/clinic_error.hpp"
#include "http/http_error.hpp"

// The one mapping from the clinic's refusals to the API's errors (docs/api.md, "Errors"): every
// route's handler wrapper (routes/common.cpp) and the two streams that answer on their own use it.

namespace legtune::server {

/// The status and body the client receives for `refusal`: bad request 400, not found 404,
/// conflict 409, unprocessable 422, unavailable 503; the body's `error` is its message, `field`
/// (when it names one) its field, and its facts add their keys.
HttpError http_error_of(const ClinicError& refusal);

}  // namespace legtune::server
