#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "legtune/analysis/ikc.hpp"
#include "legtune/analysis/ikc_statistics.hpp"
#include "legtune/analysis/ikc_summary.hpp"

// The whole IKC validation study of a data set, and its two renderings: the paper-style text
// (Appendix table with significance marks, improvements, statistics) and a JSON document. Both
// convert SI to the reported unit (N·m/kg, or degrees for kinematics) and say when the data are
// synthetic.

namespace legtune::analysis {

struct IkcReport {
  IkcStudy study;
  IkcSummary summary;
  IkcStatistics statistics;
};

IkcReport analyse_ikc(const data::Dataset& data, const IkcSettings& settings = {});
IkcReport analyse_ikc(const data::Dataset& data, const IkcMeans& means,
                      const IkcSettings& settings);

/// Significance level of the marks ('*') in the text table.
inline constexpr double kSignificanceLevel = 0.05;

nlohmann::json ikc_report_json(const IkcReport& report);
std::string ikc_report_text(const IkcReport& report);

}  // namespace legtune::analysis
