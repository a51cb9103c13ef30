#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/core/units.hpp"
#include "legtune/data/load.hpp"
#include "legtune/data/synthetic.hpp"
#include "legtune/fit/model_fit.hpp"
#include "legtune/io/fit_json.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/tuning/session.hpp"

namespace legtune::cli {

using data::Dataset;
using data::kSyntheticLabel;
using data::load_dataset;

namespace {

using nlohmann::json;

/// What the session carried from level ground to each walking task (ψ_Pot, ψ_Flx), and what the
/// regeneration did, for the report: a reader sees the slopes were individualized automatically.
json tuning_json(const tuning::TuningSession& session, const tuning::Regeneration& regen) {
  json j;
  j["regenerated"] = regen.regenerated();
  j["reused"] = regen.reused();
  j["regeneration_ms"] = regen.total_ms;
  for (const auto& piece : regen.pieces) {
    j["pieces"].push_back({{"piece", std::string(piece.name())}, {"regenerated", piece.regenerated}, {"ms", piece.ms}});
  }
  for (const auto& c : session.carried_contributions()) {
    json psi_pot = json::array(), psi_flx = json::array();
    for (int k = 0; k < c.push_off_offset_Nm_kg.size(); ++k) {
      psi_pot.push_back(c.push_off_offset_Nm_kg[k]);
      psi_flx.push_back(rad_to_deg(c.swing_flexion_offset_rad[k]));
    }
    j["carried"].push_back({{"speed_mps", c.task.speed_mps},
                            {"incline_deg", c.task.incline_deg},
                            {"push_off_offset_peak_Nm_kg", c.push_off_offset_Nm_kg.minCoeff()},
                            {"swing_flexion_offset_peak_deg",
                             rad_to_deg(c.swing_flexion_offset_rad.cwiseAbs().maxCoeff())},
                            {"psi_pot_Nm_kg", psi_pot},
                            {"psi_flx_deg", psi_flx}});
  }
  return j;
}

json fit_summary(const json& report, const fit::FitReport& fit_report) {
  return {{"vaf", report["vaf"]},
          {"reference_vaf", report["reference_vaf"]},
          {"kinematic", report["kinematic"]},
          {"sit_stand", report["sit_stand"]},
          {"excluded", io::excluded_tasks_json(fit_report)},
          {"excluded_trajectories", io::left_out_trajectories_json(fit_report)},
          {"activities", report["activities"]},
          {"notes", report["notes"]},
          {"fit_ms", report["fit_ms"]}};
}

struct FitOptions {
  std::string data = "synthetic";
  std::string profile;
  std::string out;
  std::string report;
  std::string training = "pooled_strides";
  std::string subject;
};

/// The fit's headline: what was fitted, how long it took, the VAF and LOTO figures per activity.
void print_fit_headline(const fit::FitReport& report, std::size_t walking_tasks) {
  int excluded = 0;
  for (const auto& row : report.stance) excluded += row.excluded() ? 1 : 0;
  const ModelActivities& a = report.activities;
  std::cout << fmt::format("fitted {} in {:.2f} ms (statistics built beforehand)\n",
                           a.walking && a.sit_stand ? "the walking and sit-stand models"
                           : a.walking              ? "the walking model"
                                                    : "the sit-stand model",
                           report.fit_ms);
  if (a.walking) {
    const auto loto = [&](int j) {
      const double r = report.swing[j].loto_rmse_rad;
      return std::isnan(r) ? std::string("n/a (one task)") : fmt::format("{:.2f} deg", rad_to_deg(r));
    };
    std::cout << fmt::format(
        "walking: {} tasks x 2 joints ({} excluded); stance VAF knee {:.3f} ankle {:.3f}; swing "
        "LOTO RMSE knee {} ankle {}\n",
        walking_tasks, excluded, report.stance_vaf[0], report.stance_vaf[1], loto(0), loto(1));
  }
  if (a.sit_stand) {
    std::cout << fmt::format("sit-stand: VAF knee {:.3f} ankle {:.3f}\n", report.sit_stand[0].vaf,
                             report.sit_stand[1].vaf);
  }
}

/// The fit's notes, the trajectories each stance fit left out, and the swing degrees lowered.
void print_fit_notes(const fit::FitReport& report) {
  for (const fit::UnavailableActivity& u : report.unavailable) std::cout << u.note() << "\n";
  for (const auto& row : report.stance) {
    if (row.result.excluded_trajectories.empty()) continue;
    std::vector<std::string> who;
    for (const auto& e : row.result.excluded_trajectories) who.push_back(e.subject_id);
    std::cout << fmt::format("{} {}: left out {} of {} trajectories ({}){}\n", to_string(row.joint),
                             describe(row.task), who.size(), row.result.trajectories_total,
                             fmt::join(who, ", "),
                             row.excluded() ? "; no trajectory met the limit: bridged" : "");
  }
  for (const auto& s : report.swing) {
    if (!s.degree_note.empty()) std::cout << s.degree_note << "\n";
  }
}

/// Every task's realized change: the model the leg will run against the baseline, along each
/// task's mean trajectory (tuning/realized.hpp), so what was asked and what was got sit side by
/// side.
void print_realized(const tuning::RealizedChanges& r, double push_off_applied_pct) {
  if (!r.walking.empty()) {
    std::cout << fmt::format(
        "realized (model along each task's mean trajectory, vs baseline; push-off applied to the "
        "level reference {:+.1f} %):\n",
        push_off_applied_pct);
  }
  for (const auto& w : r.walking) {
    std::cout << fmt::format(
        "  {}: push-off peak {:.3f} -> {:.3f} N*m/kg ({:+.1f} %); knee stiffness at 0/10/20/30 % "
        "of stance {:+.1f}/{:+.1f}/{:+.1f}/{:+.1f} %; swing peak flexion {:+.1f} deg\n",
        describe(w.task), w.push_off_baseline_Nm_kg, w.push_off_Nm_kg, w.push_off_change_pct,
        w.stiffness_change_pct[0], w.stiffness_change_pct[1], w.stiffness_change_pct[2],
        w.stiffness_change_pct[3], w.swing_change_deg);
  }
  const char* names[] = {"sit-to-stand", "stand-to-sit"};
  for (std::size_t d = 0; d < 2; ++d) {
    if (!r.sit_stand[d]) continue;
    const tuning::SitStandRealized& s = *r.sit_stand[d];
    std::cout << fmt::format(
        "  {}: peak knee torque {:.3f} -> {:.3f} N*m/kg ({:+.1f} %); along the motion K {:.1f} %, "
        "B {:.1f} %, theta_eq {:.1f} deg, torque {:.1f} %\n",
        names[d], s.peak_baseline_Nm_kg, s.peak_Nm_kg, s.change_pct, s.stiffness_change_pct,
        s.damping_change_pct, s.equilibrium_change_deg, s.torque_change_pct);
  }
}

fit::ModelFitSettings fit_settings(const FitOptions& o) {
  fit::ModelFitSettings settings;
  settings.training.source = fit::parse_training_source(o.training);
  settings.training.subject_id = o.subject;
  if (settings.training.source == fit::TrainingSource::kOneSubject && o.subject.empty()) {
    throw Error("fit: --training one_subject needs --subject ID");
  }
  return settings;
}

void run_fit(const FitOptions& o) {
  // Read and validate the profile before the long work: fail fast, write nothing.
  const std::optional<tuning::Profile> profile =
      o.profile.empty() ? std::nullopt : std::optional(io::load_profile(o.profile));
  const Dataset data = load_dataset(o.data);
  const fit::ModelFitSettings settings = fit_settings(o);
  tuning::TuningSession session(data, settings);
  const tuning::Regeneration regen =
      session.apply(profile ? profile->parameters : tuning::ClinicalParameters{});
  const fit::GaitModelFitter& fitter = session.fitter();
  const fit::FitReport report = fitter.report();
  json report_j = io::report_json(report);
  report_j["tuning"] = tuning_json(session, regen);
  const tuning::RealizedChanges realized = session.realized();
  report_j["realized"] = io::realized_json(realized, session.push_off_applied_pct());
  report_j["dataset"] = data.source();
  if (data.synthetic()) report_j["label"] = kSyntheticLabel;
  io::ModelFile file;
  file.model = session.model();
  file.settings = io::settings_json(settings);
  file.profile = profile ? json(io::profile_to_json(*profile)) : json(nullptr);
  file.fit_summary = fit_summary(report_j, report);
  file.dataset = data.source();
  file.created_utc = io::utc_now_iso8601();
  // Both files are complete in memory before either is written; each is written atomically.
  const std::string model_text = io::model_file_text(file);
  if (!o.report.empty()) write_file_atomically(o.report, report_j.dump(2) + "\n");
  write_file_atomically(o.out, model_text);

  print_fit_headline(report, fitter.walking_tasks().size());
  print_fit_notes(report);
  print_realized(realized, session.push_off_applied_pct());
  if (profile) {
    std::cout << fmt::format("profile '{}' applied: regenerated [{}], reused [{}] in {:.2f} ms\n",
                             profile->name, fmt::join(regen.regenerated(), ", "),
                             fmt::join(regen.reused(), ", "), regen.total_ms);
  }
  if (data.synthetic()) std::cout << kSyntheticLabel << "\n";
  std::cout << "wrote " << o.out << (o.report.empty() ? "" : " and " + o.report) << "\n";
}

struct EvalOptions {
  std::string model;
  double speed_mps = 1.0;
  double incline_deg = 0.0;
  double phase = 0.0;
  std::string activity = "walk";
  double knee_velocity_deg_s = 0.0;
};

json impedance_json(const ImpedanceParams& p) {
  return {{"stiffness_Nm_per_rad_kg", p.stiffness},
          {"damping_Nms_per_rad_kg", p.damping},
          {"equilibrium_deg", rad_to_deg(p.equilibrium)}};
}

/// Refuses a model without the asked activity, saying why from the fit's own note when the file
/// has one.
void require_activity(const io::ModelFile& file, const std::string& path, bool walking) {
  const ModelActivities& a = file.model.activities;
  if (walking ? a.walking : a.sit_stand) return;
  std::string why = walking ? "it was fitted from data without walking trials"
                            : "it was fitted from data without sit-stand trials";
  const json notes =
      file.fit_summary.is_object() ? file.fit_summary.value("notes", json::array()) : json::array();
  for (const json& n : notes) {
    if (n.is_string() && n.get<std::string>().rfind(walking ? "walking" : "sit-stand", 0) == 0)
      why = n.get<std::string>();
  }
  throw Error(
      fmt::format("eval: {} has no {} model (model.activities.{} = false; {}); refit "
                  "with {} to evaluate it",
                  path, walking ? "walking" : "sit-stand", walking ? "walking" : "sit_stand", why,
                  walking ? "walking trials" : "sit_to_stand and stand_to_sit trials"));
}

void add_sit_stand_eval(json& out, const GaitModel& m, const EvalOptions& o) {
  out["knee_velocity_deg_s"] = o.knee_velocity_deg_s;
  for (Joint j : kProsthesisJoints) {
    const auto& jm = m.sit_stand[static_cast<std::size_t>(prosthesis_index(j))];
    out[std::string(to_string(j))] =
        impedance_json(evaluate_sit_stand(jm, o.phase, deg_to_rad(o.knee_velocity_deg_s)));
  }
}

/// Walking: the task is clamped to the trained range (never extrapolated, and said so).
void add_walking_eval(json& out, const GaitModel& m, const EvalOptions& o) {
  if (!std::isfinite(o.speed_mps) || !std::isfinite(o.incline_deg)) {
    throw Error("eval: --speed and --incline must be finite numbers");
  }
  const StanceJointModel& knee = m.stance[0];
  const double v = std::clamp(o.speed_mps, knee.speeds_mps.front(), knee.speeds_mps.back());
  const double g = std::clamp(o.incline_deg, knee.inclines_deg.front(), knee.inclines_deg.back());
  const bool clamped = v != o.speed_mps || g != o.incline_deg;
  out["speed_mps"] = o.speed_mps;
  out["incline_deg"] = o.incline_deg;
  out["task_clamped"] = clamped;
  out["evaluated_speed_mps"] = v;
  out["evaluated_incline_deg"] = g;
  if (clamped) {
    out["note"] = fmt::format(
        "task ({} m/s, {} deg) is outside the trained range [{}, {}] m/s x [{}, {}] deg: "
        "evaluated at the nearest edge ({} m/s, {} deg), never extrapolated",
        format_number(o.speed_mps), format_number(o.incline_deg),
        format_number(knee.speeds_mps.front()), format_number(knee.speeds_mps.back()),
        format_number(knee.inclines_deg.front()), format_number(knee.inclines_deg.back()),
        format_number(v), format_number(g));
    std::cerr << "legtune: note: " << out["note"].get<std::string>() << "\n";
  }
  const double toe_off = evaluate_toe_off(knee, v, g);
  out["toe_off_phase"] = toe_off;
  out["in_stance"] = o.phase < toe_off;
  for (Joint j : kProsthesisJoints) {
    const auto i = static_cast<std::size_t>(prosthesis_index(j));
    json jj = impedance_json(evaluate_stance(m.stance[i], o.phase, v, g));
    jj["swing_angle_deg"] = rad_to_deg(evaluate_swing(m.swing[i], o.phase, v, g));
    out[std::string(to_string(j))] = jj;
  }
}

void run_eval(const EvalOptions& o) {
  const bool walking = o.activity == "walk";
  if (!walking && o.activity != "sit_stand") {
    throw_unexpected("eval", "--activity", "walk or sit_stand", o.activity);
  }
  if (!std::isfinite(o.phase) || o.phase < 0.0 || (walking ? o.phase >= 1.0 : o.phase > 1.0)) {
    throw Error(fmt::format("eval: --phase = {} is outside [0, 1{}", format_number(o.phase),
                            walking ? ")" : "] (sit-stand phase)"));
  }
  const io::ModelFile file = io::load_model_file(o.model);
  require_activity(file, o.model, walking);
  const GaitModel& m = file.model;
  json out;
  out["model"] = o.model;
  out["activity"] = o.activity;
  out["activities"] = {{"walking", m.activities.walking}, {"sit_stand", m.activities.sit_stand}};
  out["phase"] = o.phase;
  if (walking) {
    add_walking_eval(out, m, o);
  } else {
    add_sit_stand_eval(out, m, o);
  }
  std::cout << out.dump(2) << "\n";
}

}  // namespace

void register_fit_commands(CLI::App& app) {
  auto fo = std::make_shared<FitOptions>();
  auto* fit = app.add_subcommand(
      "fit",
      "fit the controller model (stance impedance, swing kinematics, sit-stand) and write it");
  add_data_option(fit, fo->data);
  fit->add_option("--profile", fo->profile,
                  "tuning profile (legtune-profile JSON): applied to the training set, stored in the model file");
  fit->add_option("--out", fo->out, "model file to write (JSON)")->required();
  fit->add_option("--report", fo->report, "fit report to write (JSON)");
  fit->add_option("--training", fo->training,
                  "training set: pooled_strides (default), population_mean, one_subject");
  fit->add_option("--subject", fo->subject, "subject id for --training one_subject");
  fit->callback([fo] { run_fit(*fo); });

  auto eo = std::make_shared<EvalOptions>();
  auto* ev = app.add_subcommand("eval", "evaluate a model file at a task and phase (prints JSON)");
  ev->add_option("--model", eo->model, "model file (JSON)")->required();
  ev->add_option("--speed", eo->speed_mps, "walking speed, m/s")->capture_default_str();
  ev->add_option("--incline", eo->incline_deg, "ground incline, deg")->capture_default_str();
  ev->add_option("--phase", eo->phase, "phase: walking [0, 1), sit-stand [0, 1]")->required();
  ev->add_option("--activity", eo->activity, "walk (default) or sit_stand");
  ev->add_option("--knee-velocity", eo->knee_velocity_deg_s,
                 "knee velocity for sit_stand, deg/s (flexion +)");
  ev->callback([eo] { run_eval(*eo); });
}

}  // namespace legtune::cli
