#include "clinic/blinding.hpp"

namespace legtune::server {

Disclosure disclosure(const AssessmentRecord& a) {
  const bool revealed = !a.revealed_utc.empty();
  return {revealed, revealed};
}

bool checksum_shown(const ExportRecord& r, const AssessmentRecord* assessment) {
  if (r.kind != ExportKind::kTrial) return true;
  return assessment != nullptr && assessment->id == r.assessment_id &&
         disclosure(*assessment).checksums;
}

}  // namespace legtune::server
