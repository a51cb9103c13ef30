#pragma once
#include "clinic/clinic_db.hpp"

// The blinding rule, written once: until an assessment is revealed, nothing that tells its two
// conditions apart leaves the server. That is which condition each presentation of a trial is,
// the summary per condition, and the checksum of its trial exports (the two conditions' packages
// differ in their CRC-32). Every response that shows an assessment or an export asks here.

namespace legtune::server {

struct Disclosure {
  bool conditions = false;  ///< each presentation's condition, and the summary
  bool checksums = false;   ///< the CRC-32 of the assessment's trial exports
};

/// What may be shown of assessment `a` and of its trial exports now.
Disclosure disclosure(const AssessmentRecord& a);

/// Whether export `r`'s checksum may be shown: always for an export of a revision; for a trial
/// export only when `assessment` (the one it belongs to) is given and discloses it. Where the
/// caller does not look the assessment up (nullptr: the export history and the report), a trial's
/// checksum is withheld.
bool checksum_shown(const ExportRecord& r, const AssessmentRecord* assessment);

}  // namespace legtune::server
