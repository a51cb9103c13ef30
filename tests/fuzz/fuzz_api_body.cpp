// libFuzzer harness: the tuning interface's JSON request bodies, read as the service reads them
// (server/http/request_json: parse_body and the field readers; the tuning endpoints'
// candidate_profile, server/routes/parameter_request).
// An input may be refused only with an HttpError of a 4xx status whose body names the error (the
// client's mistake, never a 500), or a legtune::Error; a candidate the readers accept must obey
// every rule of the parameter table, and every answer must serialise to a response.
#include <cstddef>
#include <cstdint>
#include <string>

#include "clinic/records_json.hpp"
#include "fuzz_support.hpp"
#include "http/http_error.hpp"
#include "http/request_json.hpp"
#include "routes/parameter_request.hpp"

namespace {

using legtune::fuzz::fail;

void read_body(const std::string& text) {
  namespace server = legtune::server;
  const nlohmann::json body = server::parse_body(text);
  // The patient and profile endpoints' fields, then the tuning endpoints' candidate.
  (void)server::text_field(body, legtune::kPatientNameRule, false);
  (void)server::number_field(body, "mass_kg", false);
  (void)server::integer_field(body, "revision", false);
  (void)server::bool_field(body, "replace");
  server::require_known_keys(body, {"parameters", "split_sit_stand", "revision", "name",
                                    "mass_kg", "replace"});
  const legtune::tuning::Profile candidate = server::candidate_profile({}, body);
  if (legtune::tuning::find_violation(candidate)) fail("an accepted candidate breaks a rule");
  (void)server::parameter_values_json(candidate.parameters).dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(legtune::fuzz::as_text(data, size));
  legtune::fuzz::expect_only_errors([&] {
    try {
      read_body(text);
    } catch (const legtune::server::HttpError& e) {
      if (e.status < 400 || e.status > 499) fail("a request body answered with a non-4xx status");
      if (!e.body.contains("error") || !e.body["error"].is_string()) fail("an answer names no error");
      (void)e.body.dump();  // what the client receives must serialise
    }
  });
  return 0;
}
