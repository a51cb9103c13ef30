#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "clinic/clinic_db.hpp"

// The plain records' fields, each listed once: the table's column and the API's key share the
// name, so one list selects and reads a row (calibrations and exports select these columns; the
// sessions' SELECT names them in this order, with the count of iterations) and writes the JSON
// (docs/api.md). Fields with shown = false are stored but not in the API's object.

namespace legtune::server {

template <class Record>
struct Field {
  std::string_view name;
  std::variant<Id Record::*, int Record::*, std::string Record::*, std::optional<Id> Record::*,
               ExportKind Record::*>
      member;
  bool shown = true;
};

inline constexpr std::array<Field<SessionRecord>, 7> kSessionFields{{
    {"id", &SessionRecord::id},
    {"patient_id", &SessionRecord::patient_id},
    {"date", &SessionRecord::date},
    {"clinician", &SessionRecord::clinician},
    {"notes", &SessionRecord::notes},
    {"created_utc", &SessionRecord::created_utc},
    {"iterations", &SessionRecord::iterations},  // counted, not a column
}};

inline constexpr std::array<Field<CalibrationRecord>, 6> kCalibrationFields{{
    {"id", &CalibrationRecord::id},
    {"patient_id", &CalibrationRecord::patient_id, false},
    {"parameter", &CalibrationRecord::parameter},
    {"preferred", &CalibrationRecord::preferred},
    {"notes", &CalibrationRecord::notes},
    {"recorded_utc", &CalibrationRecord::recorded_utc},
}};

inline constexpr std::array<Field<ExportRecord>, 7> kExportFields{{
    {"path", &ExportRecord::path},
    {"crc32", &ExportRecord::crc32},
    {"created_utc", &ExportRecord::created_utc},
    {"kind", &ExportRecord::kind},
    {"revision", &ExportRecord::revision},
    {"name", &ExportRecord::name, false},
    {"assessment_id", &ExportRecord::assessment_id, false},
}};

/// The record's shown fields as a JSON object.
template <class Record, std::size_t N>
nlohmann::json fields_json(const Record& r, const std::array<Field<Record>, N>& fields) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<Record>& f : fields) {
    if (!f.shown) continue;
    std::visit(
        [&](auto member) {
          const auto& value = r.*member;
          using Value = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<Value, std::optional<Id>>)
            j[std::string(f.name)] = value ? nlohmann::json(*value) : nlohmann::json(nullptr);
          else if constexpr (std::is_same_v<Value, ExportKind>)
            j[std::string(f.name)] = to_string(value);
          else
            j[std::string(f.name)] = value;
        },
        f.member);
  }
  return j;
}

}  // namespace legtune::server
