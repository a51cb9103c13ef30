#include "legtune/analysis/ikc_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/plot/svg_chart.hpp"
#include "legtune/plot/svg_document.hpp"

namespace legtune::analysis {

using data::Curve;
using data::kSyntheticLabel;

namespace {

using plot::Document;
using plot::Frame;
using plot::Stroke;

// Incline colours: declines blue, level grey, inclines red (darker = steeper).
std::string incline_color(double incline_deg) {
  if (incline_deg <= -7.5) return "#1f4e9c";
  if (incline_deg < 0.0) return "#6baed6";
  if (incline_deg == 0.0) return "#7f7f7f";
  if (incline_deg < 7.5) return "#fb8a6a";
  return "#b2182b";
}

// Speed as the dash pattern: slow dotted, baseline-speed solid, fast dashed.
std::string speed_dash(double speed_mps, double baseline_speed_mps) {
  if (speed_mps < baseline_speed_mps) return "2,3";
  if (speed_mps > baseline_speed_mps) return "7,4";
  return "";
}

// Joint colours of the paper's Fig. 3: ankle green, knee blue, hip orange.
std::string joint_color(Joint joint) {
  switch (joint) {
    case Joint::kAnkle:
      return "#2ca02c";
    case Joint::kKnee:
      return "#1f77b4";
    case Joint::kHip:
      return "#ff7f0e";
  }
  return "#000000";
}

std::string capitalized(std::string_view s) {
  std::string out(s);
  if (!out.empty()) out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

std::string pretty_unit(IkcKind kind) {
  return kind == IkcKind::kKinetic ? "N·m/kg" : "deg";
}

std::string signed_number(double v) {
  std::string out = v > 0 ? "+" : "";
  out += format_number(v);
  return out;
}

void draw_synthetic_notice(Document& doc, const IkcStudy& study, double x, double y) {
  if (study.synthetic) doc.text(x, y, kSyntheticLabel, 12, "middle", 0, true);
}

}  // namespace

namespace {

/// One task's contribution curve in a joint's panel, in display units.
struct ContributionLine {
  Task task;
  std::vector<double> y;
  bool baseline;
};

/// A joint's contribution curves for `subject`, the baseline task last (drawn on top), and the
/// y range covering all of them and zero.
std::pair<std::vector<ContributionLine>, std::pair<double, double>> contribution_lines(
    const IkcMeans& means, std::size_t subject, Joint joint, double scale) {
  std::vector<ContributionLine> lines;
  double lo = 0.0, hi = 0.0;
  for (std::size_t t = 0; t < means.tasks().size(); ++t) {
    if (!means.has(subject, t) || means.subjects_with(t) < 2) continue;
    const Curve c = means.contribution(subject, t, joint) * scale;
    lines.push_back({means.tasks()[t], std::vector<double>(c.data(), c.data() + c.size()),
                     t == means.baseline_task()});
    lo = std::min(lo, c.minCoeff());
    hi = std::max(hi, c.maxCoeff());
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return !a.baseline && b.baseline; });
  return {std::move(lines), {lo, hi}};
}

void draw_contribution_lines(Document& doc, const Frame& f,
                             const std::vector<ContributionLine>& lines, double baseline_speed) {
  doc.line(f.px(0), f.py(0), f.px(100), f.py(0), {"#444444", 0.8, "4,3"});
  for (const ContributionLine& l : lines) {
    std::vector<std::pair<double, double>> pts;
    for (std::size_t k = 0; k < l.y.size(); ++k) {
      pts.emplace_back(f.px(100.0 * phase_at(k)), f.py(l.y[k]));
    }
    const Stroke s = l.baseline ? Stroke{"#000000", 3.2, ""}
                                : Stroke{incline_color(l.task.incline_deg), 1.3,
                                         speed_dash(l.task.speed_mps, baseline_speed)};
    doc.polyline(pts, s);
  }
}

/// Legend at (lx, ly): inclines (colour), speeds (dash), the baseline task (bold).
void draw_task_legend(Document& doc, const IkcStudy& study, double lx, double ly) {
  doc.text(lx, ly, "Incline (colour)", 12, "start", 0, true);
  std::vector<double> inclines, speeds;
  for (const Task& t : study.tasks) {
    if (std::find(inclines.begin(), inclines.end(), t.incline_deg) == inclines.end())
      inclines.push_back(t.incline_deg);
    if (std::find(speeds.begin(), speeds.end(), t.speed_mps) == speeds.end())
      speeds.push_back(t.speed_mps);
  }
  std::sort(inclines.begin(), inclines.end());
  for (double inc : inclines) {
    ly += 18;
    doc.line(lx, ly - 4, lx + 28, ly - 4, {incline_color(inc), 2.0, ""});
    doc.text(lx + 34, ly, signed_number(inc) + " deg", 11);
  }
  ly += 30;
  doc.text(lx, ly, "Speed (line style)", 12, "start", 0, true);
  for (double sp : speeds) {
    ly += 18;
    doc.line(lx, ly - 4, lx + 28, ly - 4,
             {"#555555", 1.5, speed_dash(sp, study.baseline.speed_mps)});
    doc.text(lx + 34, ly, format_number(sp) + " m/s", 11);
  }
  ly += 30;
  doc.line(lx, ly - 4, lx + 28, ly - 4, {"#000000", 3.2, ""});
  doc.text(lx + 34, ly, "baseline task", 11, "start", 0, true);
  ly += 16;
  doc.text(lx + 34, ly, describe(study.baseline), 10);
}

}  // namespace

std::string ikc_trajectories_svg(const IkcStudy& study, const IkcMeans& means,
                                 std::size_t subject) {
  if (subject >= study.subject_ids.size()) {
    throw_out_of_bounds("ikc figure", "subject index", static_cast<double>(subject), 0,
                        static_cast<double>(study.subject_ids.size()) - 1);
  }
  const IkcKind kind = study.settings.kind;
  constexpr double kPanelWidth = 330, kPanelHeight = 300, kLeft = 80, kTop = 90, kGap = 85;
  const double width = kLeft + 3 * kPanelWidth + 2 * kGap + 200;
  Document doc(width, kTop + kPanelHeight + 80);
  doc.text(width / 2, 28,
           fmt::format("Individual {} contributions of {} across walking tasks (LOO = other {} "
                       "subjects)",
                       kind == IkcKind::kKinetic ? "kinetic" : "kinematic",
                       study.subject_ids[subject], study.subject_ids.size() - 1),
           16, "middle", 0, true);
  draw_synthetic_notice(doc, study, width / 2, 48);
  for (std::size_t p = 0; p < kIkcJoints.size(); ++p) {
    const Joint joint = kIkcJoints[p];
    const auto [lines, range] = contribution_lines(means, subject, joint, display_scale(kind));
    const auto [y_lo, y_hi] = plot::nice_range(range.first, range.second);
    const Frame f{kLeft + static_cast<double>(p) * (kPanelWidth + kGap),
                  kTop,
                  kPanelWidth,
                  kPanelHeight,
                  0.0,
                  100.0,
                  y_lo,
                  y_hi};
    f.draw_axes(doc, capitalized(to_string(joint)), "Gait phase (% of stride)",
                fmt::format("IKC ({})", pretty_unit(kind)));
    draw_contribution_lines(doc, f, lines, study.baseline.speed_mps);
  }
  draw_task_legend(doc, study, kLeft + 3 * kPanelWidth + 2 * kGap + 25, kTop + 10);
  return doc.str();
}

std::string improvement_boxplot_svg(const IkcStudy& study) {
  const IkcKind kind = study.settings.kind;
  const double scale = display_scale(kind);
  std::vector<double> inclines;
  for (const Task& t : study.tasks) {
    if (t.speed_mps == study.baseline.speed_mps &&
        std::find(inclines.begin(), inclines.end(), t.incline_deg) == inclines.end()) {
      inclines.push_back(t.incline_deg);
    }
  }
  std::sort(inclines.begin(), inclines.end());
  std::vector<plot::BoxChart> charts;
  for (Joint joint : kIkcJoints) {
    plot::BoxChart c;
    c.title = capitalized(to_string(joint));
    c.x_label = "Incline (deg)";
    c.y_label = fmt::format("RMSE improvement ({}), + = better fit", pretty_unit(kind));
    c.zero_line = true;
    for (double incline : inclines) {
      plot::BoxGroup g;
      g.label = signed_number(incline);
      g.color = joint_color(joint);
      for (const IkcRow& r : study.rows) {
        if (r.joint == joint && r.task.speed_mps == study.baseline.speed_mps &&
            r.task.incline_deg == incline) {
          g.values.push_back(r.improvement() * scale);
        }
      }
      c.groups.push_back(std::move(g));
    }
    charts.push_back(std::move(c));
  }
  std::string title = fmt::format(
      "{} RMSE improvement over the LOO average by incline, walking at {} m/s (each box: all "
      "subjects)",
      kind == IkcKind::kKinetic ? "Kinetic" : "Kinematic", format_number(study.baseline.speed_mps));
  if (study.synthetic) title += " - SYNTHETIC data";
  return plot::render_panels(title, charts, 3, 500, 380);
}

std::vector<std::filesystem::path> write_ikc_figures(const IkcReport& report, const IkcMeans& means,
                                                     const std::filesystem::path& dir,
                                                     std::size_t subject) {
  const IkcStudy& study = report.study;
  const std::string kind(to_string(study.settings.kind));
  // Render everything before writing anything, so a failure leaves no half set of figures.
  const std::string trajectories = ikc_trajectories_svg(study, means, subject);
  const std::string boxes = improvement_boxplot_svg(study);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("ikc figures: cannot create directory " + dir.string() + ": " + ec.message());
  const std::filesystem::path a =
      dir / ("ikc_" + kind + "_trajectories_" + study.subject_ids[subject] + ".svg");
  const std::filesystem::path b = dir / ("ikc_" + kind + "_improvement_by_incline.svg");
  write_file_atomically(a, trajectories);
  write_file_atomically(b, boxes);
  return {a, b};
}

}  // namespace legtune::analysis
