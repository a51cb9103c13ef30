#include "legtune/analysis/ikc_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "legtune/data/synthetic.hpp"

namespace legtune::analysis {

using data::Dataset;
using data::kSyntheticLabel;

namespace {

using nlohmann::json;

std::string joint_name(std::size_t slot) {
  return std::string(to_string(kIkcJoints[slot]));
}

std::string capitalized(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

json method_means_json(const MethodMeans& m, double scale) {
  return {{"individualized_rmse", m.individualized * scale},
          {"loo_rmse", m.untuned * scale},
          {"tasks", m.tasks}};
}

json group_json(const GroupSummary& g, double scale) {
  json j = {{"label", g.label},
            {"share_improved", g.share_improved},
            {"share_improved_rows", g.share_improved_rows}};
  for (std::size_t s = 0; s < kIkcJoints.size(); ++s) {
    const JointSummary& js = g.joints[s];
    j["average"][joint_name(s)] = method_means_json(js.average, scale);
    j["improvement"][joint_name(s)] = {{"abs", js.improvement.abs * scale},
                                       {"pct", js.improvement.pct}};
    j["share_improved_by_joint"][joint_name(s)] = js.share_improved;
  }
  return j;
}

json anova_json(const AnovaTable& a, double scale2) {
  json rows = json::array();
  const auto add = [&rows, scale2](const AnovaRow& r) {
    rows.push_back({{"factor", r.source},
                    {"ss", r.ss * scale2},
                    {"df", r.df},
                    {"ms", r.ms * scale2},
                    {"f", r.f},
                    {"p", r.p}});
  };
  for (const AnovaRow& r : a.effects) add(r);
  add(a.residual);
  return {{"sum_of_squares", "type II"},
          {"model", "main effects: subject + speed + incline + joint + method"},
          {"observations", a.observations},
          {"total_ss", a.total_ss * scale2},
          {"rows", rows}};
}

json tukey_rows(const std::vector<TukeyComparison>& rows, const std::string& family, double scale) {
  json out = json::array();
  for (const TukeyComparison& c : rows) {
    out.push_back({{"family", family},
                   {"group_a", c.group_a},
                   {"group_b", c.group_b},
                   {"difference", c.difference * scale},
                   {"lower", c.lower * scale},
                   {"upper", c.upper * scale},
                   {"q", c.q},
                   {"p_adjusted", c.p_adjusted}});
  }
  return out;
}

std::string format_p(double p) {
  if (std::isnan(p)) return "n/a";
  if (p < 1e-4) return fmt::format("{:.1e}", p);
  return fmt::format("{:.4f}", p);
}

/// Tukey p-values are 1 − CDF with the CDF accurate to ~1e-9 (studentized_range.hpp): below that
/// only a bound is honest.
std::string format_tukey_p(double p) {
  return p < 1e-9 ? "<1e-9" : format_p(p);
}

std::string mark(double p) {
  return p < kSignificanceLevel ? "*" : " ";
}

void append_table(std::string& out, const IkcReport& r, double scale) {
  const GroupSummary& all = r.summary.all;
  out += fmt::format("{:<22}", "");
  for (const std::string& id : r.study.subject_ids) out += fmt::format("{:>7}", id);
  out += fmt::format("{:>10}\n", "Average");
  for (int method = 0; method < 2; ++method) {
    for (std::size_t j = 0; j < kIkcJoints.size(); ++j) {
      const std::string head = j == 0 ? (method == 0 ? "Individualized" : "LOO (un-tuned)") : "";
      out += fmt::format("{:<15}{:<7}", head, capitalized(joint_name(j)));
      for (const auto& row : all.cells) {
        const double v = method == 0 ? row[j].individualized : row[j].untuned;
        out += std::isnan(v) ? fmt::format("{:>7}", "-") : fmt::format("{:>7.3f}", v * scale);
      }
      const MethodMeans& avg = all.joints[j].average;
      const double v = method == 0 ? avg.individualized : avg.untuned;
      out += fmt::format("{:>9.3f}{}\n", v * scale,
                         method == 0 ? mark(r.statistics.ttest_subjects[j].p) : " ");
    }
  }
}

void append_groups(std::string& out, const std::vector<GroupSummary>& groups, double scale,
                   std::string_view unit) {
  out += fmt::format("  {:<18}", "");
  for (std::size_t j = 0; j < kIkcJoints.size(); ++j) {
    out += fmt::format("{:>24}", capitalized(joint_name(j)) + " improvement");
  }
  out += fmt::format("{:>10}\n", "wins");
  for (const GroupSummary& g : groups) {
    out += fmt::format("  {:<18}", g.label);
    for (const JointSummary& js : g.joints) {
      out += fmt::format("{:>24}", fmt::format("{:+.3f} {} ({:+.0f} %)", js.improvement.abs * scale,
                                               unit, js.improvement.pct));
    }
    out += fmt::format("{:>8.0f} %\n", 100.0 * g.share_improved);
  }
}

void append_tukey(std::string& out, const std::vector<TukeyComparison>& rows, double scale) {
  for (const TukeyComparison& c : rows) {
    out += fmt::format("  {:<26} vs {:<26} diff {:+.4f} [{:+.4f}, {:+.4f}]  p adj {}{}\n",
                       c.group_b, c.group_a, c.difference * scale, c.lower * scale, c.upper * scale,
                       format_tukey_p(c.p_adjusted), mark(c.p_adjusted));
  }
}

}  // namespace

IkcReport analyse_ikc(const Dataset& data, const IkcSettings& settings) {
  const IkcMeans means(data, settings);
  return analyse_ikc(data, means, settings);
}

IkcReport analyse_ikc(const Dataset& data, const IkcMeans& means, const IkcSettings& settings) {
  IkcReport r;
  r.study = run_ikc_study(data, means, settings);
  r.summary = summarize_ikc(r.study);
  r.statistics = ikc_statistics(r.study);
  return r;
}

namespace {

json units_json(const std::string& unit) {
  return {{"rmse", unit},
          {"improvement_abs", unit},
          {"improvement_pct", "%"},
          {"anova_ss", "(" + unit + ")^2"},
          {"anova_ms", "(" + unit + ")^2"},
          {"tukey_difference", unit},
          {"share_improved", "fraction of (subject, joint) cells"},
          {"share_improved_rows", "fraction of (subject, task, joint) rows"}};
}

json rows_json(const IkcStudy& study, double scale) {
  json rows = json::array();
  for (const IkcRow& row : study.rows) {
    rows.push_back({{"subject", study.subject_ids[row.subject]},
                    {"joint", std::string(to_string(row.joint))},
                    {"speed_mps", row.task.speed_mps},
                    {"incline_deg", row.task.incline_deg},
                    {"individualized_rmse", row.individualized_rmse * scale},
                    {"untuned_rmse", row.untuned_rmse * scale}});
  }
  return rows;
}

json ttest_json(const TTestResult& t, std::string_view over) {
  return {{"t", t.t},     {"df", t.df},
          {"p", t.p},     {"pairs", t.pairs},
          {"over", over}, {"alternative", "individualized < untuned (one-tailed, paired)"}};
}

/// The Appendix table's cells (subject × joint), its Average row, the improvement and the
/// paired t-tests of each joint.
void add_table_json(json& j, const IkcReport& r, double scale) {
  const GroupSummary& all = r.summary.all;
  for (std::size_t s = 0; s < all.cells.size(); ++s) {
    for (std::size_t k = 0; k < kIkcJoints.size(); ++k) {
      j["table"][r.study.subject_ids[s]][joint_name(k)] = method_means_json(all.cells[s][k], scale);
    }
  }
  for (std::size_t k = 0; k < kIkcJoints.size(); ++k) {
    const JointSummary& js = all.joints[k];
    j["average"][joint_name(k)] = method_means_json(js.average, scale);
    j["improvement"][joint_name(k)] = {{"abs", js.improvement.abs * scale},
                                       {"pct", js.improvement.pct}};
    j["ttest_subjects"][joint_name(k)] = ttest_json(
        r.statistics.ttest_subjects[k], "subjects' averages over tasks (the table's cells)");
    j["ttest"][joint_name(k)] =
        ttest_json(r.statistics.ttest[k], "(subject, task) rows (not independent)");
  }
  j["share_improved"] = all.share_improved;
  j["share_improved_rows"] = all.share_improved_rows;
}

/// The summaries by incline or by speed, each group tagged with its value under `key`.
json groups_json(const std::vector<GroupSummary>& groups, const char* key,
                 double GroupSummary::*value, double scale) {
  json out = json::array();
  for (const GroupSummary& g : groups) {
    json gj = group_json(g, scale);
    gj[key] = g.*value;
    out.push_back(std::move(gj));
  }
  return out;
}

json tukey_json(const IkcStatistics& statistics, double scale) {
  json rows = tukey_rows(statistics.tukey_method, "method within joint", scale);
  for (auto& row : tukey_rows(statistics.tukey_incline, "incline", scale)) {
    rows.push_back(std::move(row));
  }
  return {{"method", "Tukey-Kramer, error term = ANOVA residual"},
          {"confidence", statistics.confidence},
          {"error_ms", statistics.anova.residual.ms * scale * scale},
          {"error_df", statistics.anova.residual.df},
          {"rows", std::move(rows)}};
}

}  // namespace

json ikc_report_json(const IkcReport& r) {
  const IkcKind kind = r.study.settings.kind;
  const double scale = display_scale(kind);
  json j;
  j["analysis"] = "ikc";
  j["kind"] = std::string(to_string(kind));
  j["data"] = {{"source", r.study.source}, {"synthetic", r.study.synthetic}};
  if (r.study.synthetic) j["data"]["notice"] = kSyntheticLabel;
  j["baseline"] = {{"speed_mps", r.study.baseline.speed_mps},
                   {"incline_deg", r.study.baseline.incline_deg}};
  j["units"] = units_json(std::string(display_unit(kind)));
  j["rows"] = rows_json(r.study, scale);
  add_table_json(j, r, scale);
  j["by_incline"] =
      groups_json(r.summary.by_incline, "incline_deg", &GroupSummary::incline_deg, scale);
  j["by_speed"] = groups_json(r.summary.by_speed, "speed_mps", &GroupSummary::speed_mps, scale);
  j["anova"] = anova_json(r.statistics.anova, scale * scale);
  j["tukey"] = tukey_json(r.statistics, scale);
  j["notes"] = r.study.notes;
  return j;
}

namespace {

/// Each joint's improvement with its two t-tests, and the shares of cells and rows improved.
void append_improvement(std::string& out, const IkcReport& r, double scale,
                        const std::string& unit) {
  const GroupSummary& all = r.summary.all;
  out += "Improvement (LOO − individualized, positive = better fit):\n";
  for (std::size_t k = 0; k < kIkcJoints.size(); ++k) {
    const JointSummary& js = all.joints[k];
    const TTestResult& ts = r.statistics.ttest_subjects[k];
    const TTestResult& t = r.statistics.ttest[k];
    out += fmt::format(
        "  {:<6} {:+.3f} {} ({:+.0f} %)   over subjects: t = {:.3f}, df = {:.0f}, "
        "one-tailed p = {}{}   (over rows: t = {:.3f}, df = {:.0f}, p = {})\n",
        capitalized(joint_name(k)), js.improvement.abs * scale, unit, js.improvement.pct, ts.t,
        ts.df, format_p(ts.p), mark(ts.p), t.t, t.df, format_p(t.p));
  }
  out += fmt::format(
      "The baseline method was more predictive than the LOO for {:.0f} % of (subject, joint) "
      "cells and {:.0f} % of (subject, task, joint) rows.\n"
      "The per-row test treats a subject's tasks as independent (pseudo-replication); the "
      "headline test is over the subjects' averages.\n\n",
      100.0 * all.share_improved, 100.0 * all.share_improved_rows);
}

void append_anova(std::string& out, const AnovaTable& a, double scale, const std::string& unit) {
  out += fmt::format(
      "\nN-way ANOVA, main effects, type II sums of squares ({} observations; "
      "SS in ({})^2):\n",
      a.observations, unit);
  out +=
      fmt::format("  {:<10}{:>12}{:>6}{:>12}{:>10}{:>12}\n", "factor", "SS", "df", "MS", "F", "p");
  for (const AnovaRow& row : a.effects) {
    out += fmt::format("  {:<10}{:>12.5f}{:>6.0f}{:>12.5f}{:>10.2f}{:>12}{}\n", row.source,
                       row.ss * scale * scale, row.df, row.ms * scale * scale, row.f,
                       format_p(row.p), mark(row.p));
  }
  out += fmt::format("  {:<10}{:>12.5f}{:>6.0f}{:>12.5f}\n", a.residual.source,
                     a.residual.ss * scale * scale, a.residual.df, a.residual.ms * scale * scale);
}

void append_tukey_families(std::string& out, const IkcStatistics& statistics, double scale,
                           const std::string& unit) {
  out += fmt::format(
      "\nTukey-Kramer ({:.0f} % family-wise), method within joint (family of 6 "
      "joint x method cells; diff in {}):\n",
      100.0 * statistics.confidence, unit);
  append_tukey(out, statistics.tukey_method, scale);
  if (!statistics.tukey_incline.empty()) {
    out += fmt::format("Tukey-Kramer between inclines (RMSE of both methods; diff in {}):\n", unit);
    append_tukey(out, statistics.tukey_incline, scale);
  }
}

}  // namespace

std::string ikc_report_text(const IkcReport& r) {
  const IkcKind kind = r.study.settings.kind;
  const double scale = display_scale(kind);
  const std::string unit(display_unit(kind));
  std::string out;
  if (r.study.synthetic) out += fmt::format("*** {} ***\n", kSyntheticLabel);
  out += fmt::format("IKC validation study ({}), data: {}\n", to_string(kind), r.study.source);
  out += fmt::format(
      "Baseline task {}; {} subjects, {} walking tasks, {} rows. RMSE in {} over "
      "{} phase points.\n\n",
      describe(r.study.baseline), r.study.subject_ids.size(), r.study.tasks.size(),
      r.study.rows.size(), unit, kPhasePoints);
  append_table(out, r, scale);
  out += fmt::format(
      "* individualized below LOO: one-tailed paired t-test over the subjects' averages p < {}\n\n",
      kSignificanceLevel);
  append_improvement(out, r, scale, unit);
  out += "By incline:\n";
  append_groups(out, r.summary.by_incline, scale, unit);
  out += "By speed:\n";
  append_groups(out, r.summary.by_speed, scale, unit);
  append_anova(out, r.statistics.anova, scale, unit);
  append_tukey_families(out, r.statistics, scale, unit);
  if (!r.study.notes.empty()) {
    out += "\nNotes:\n";
    for (const std::string& n : r.study.notes) out += "  - " + n + "\n";
  }
  return out;
}

}  // namespace legtune::analysis
