#include "clinic/clinic_error.hpp"

namespace legtune::server {

ClinicError ClinicError::of(const Violation& v, std::string_view prefix) {
  std::string field = std::string(prefix) + v.field;
  if (!v.bounded) return {ClinicErrorKind::kBadRequest, v.message, std::move(field)};
  return {ClinicErrorKind::kUnprocessable, v.message, std::move(field), v};
}

}  // namespace legtune::server
