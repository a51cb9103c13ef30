#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <thread>
#include <vector>

#include "api_client.hpp"
#include "legtune/tuning/presets.hpp"
#include "support/cli.hpp"

// Records that must not break or lie: a text the library refuses is refused before anything is
// committed, a reveal reads its body before ending the blinding, a trial cannot be stored after
// the reveal that summarised the assessment, and an assessment cannot hold a profile its data
// cannot realise (its export would fail in front of the patient and unblind it).

namespace legtune::server {

using nlohmann::json;
using test::Client;
using test::fresh_dir;
using test::Id;
using test::options_in;
using test::Reply;
using test::RunningServer;

namespace {

std::string patient_path(Id id, const std::string& rest = "") {
  return "/api/patients/" + std::to_string(id) + rest;
}

Id new_patient(Client& c) {
  return c.post("/api/patients", {{"name", "R.C."}, {"mass_kg", 70}}).body["id"].get<Id>();
}

/// A built-in preset that changes a sit-stand parameter (found, not assumed).
std::string sit_stand_preset() {
  for (const auto& preset : tuning::builtin_presets())
    if (preset.parameters.sit_to_stand_pct != 0.0 || preset.parameters.stand_to_sit_pct != 0.0)
      return std::string(preset.name);
  return "";
}

// The probe's case: 67 CJK characters (201 bytes) passed the server's 100 characters, broke the
// library's 200 bytes after the row was committed, and the profile list answered 500 from then on.
// One rule now, in characters: 100 such characters (300 bytes) are a name, 101 are not, and a
// refused name leaves the list readable and empty.
TEST(ServerRecords, AProfileNameTheLibraryRefusesIsRefusedBeforeItIsRecorded) {
  const auto dir = fresh_dir("records-names");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = new_patient(c);
  std::string cjk;
  for (int i = 0; i < 101; ++i) cjk += "\xe5\x90\x8d";  // 名: 101 characters, 303 bytes
  Reply over = c.post(patient_path(id, "/profiles"), {{"name", cjk}});
  EXPECT_EQ(over.status, 422) << over.body.dump();
  EXPECT_EQ(over.body["field"], "name");
  EXPECT_EQ(over.body["value"], 101);
  EXPECT_EQ(over.body["upper"], 100);
  const std::string cases[] = {std::string("a\0b", 3), "a\x1b[31mred", "two\nlines", "tab\there",
                               "c1\xc2\x9b"};
  for (const std::string& name : cases) {
    Reply r = c.post(patient_path(id, "/profiles"), {{"name", name}});
    EXPECT_EQ(r.status, 400) << r.body.dump();
    EXPECT_EQ(r.body["field"], "name") << r.body.dump();
    Reply list = c.get(patient_path(id, "/profiles"));
    ASSERT_EQ(list.status, 200) << list.body.dump();  // the list still reads
    EXPECT_TRUE(list.body["profiles"].empty());
  }
  // At the limit: 100 such characters (300 bytes) are recorded and read back.
  const std::string fits = cjk.substr(0, 300);
  EXPECT_EQ(c.post(patient_path(id, "/profiles"), {{"name", fits}}).status, 201);
  Reply list = c.get(patient_path(id, "/profiles"));
  ASSERT_EQ(list.status, 200);
  ASSERT_EQ(list.body["profiles"].size(), 1u) << list.body.dump();
  EXPECT_EQ(list.body["profiles"][0]["name"], fits);
  std::filesystem::remove_all(dir);
}

// Every free-text field of the records has one rule, published by GET /api/parameters (the
// numbers below are docs/api.md's). For each field: one character over its limit is answered 422
// naming the field, the count and the bound; a terminal escape (and, in a name, a newline) 400
// naming the field and the character; in neither case is anything recorded. The limit itself and,
// in free text, newlines and tabs are accepted.
TEST(ServerRecords, EveryTextFieldHasOneRuleCheckedBeforeAnythingIsRecorded) {
  const auto dir = fresh_dir("records-text");
  RunningServer server(options_in(dir));
  Client c = server.client();
  json rules = c.get("/api/parameters").body["text_rules"];
  const std::map<std::string, std::pair<int, bool>> documented = {
      {"patient.name", {200, false}},   {"patient.notes", {10000, true}},
      {"session.date", {40, false}},    {"session.clinician", {200, false}},
      {"session.notes", {10000, true}}, {"profile.name", {100, false}},
      {"profile.notes", {10000, true}}, {"trial.observations", {2000, true}},
      {"calibration.notes", {2000, true}}};
  ASSERT_EQ(rules.size(), documented.size()) << rules.dump();
  for (const auto& [rule, limit] : documented) {
    EXPECT_EQ(rules[rule]["max_chars"], limit.first) << rule;
    EXPECT_EQ(rules[rule]["free_text"], limit.second) << rule;
  }
  const Id id = new_patient(c);
  Reply assessment = c.post(patient_path(id, "/assessments"),
                            {{"profile_a", "baseline"}, {"profile_b", "baseline"}, {"trials", 1}});
  ASSERT_EQ(assessment.status, 201) << assessment.body.dump();
  const std::string trial = patient_path(
      id, "/assessments/" + std::to_string(assessment.body["id"].get<Id>()) + "/trials/1");
  // What each field's request is (non-const replies throughout: a key missing from an unexpected
  // answer then reads as null, where a const json's operator[] is undefined behaviour).
  struct Probe {
    std::string rule, path, field;
    std::function<json(const std::string&)> body;
  };
  const std::vector<Probe> probes = {
      {"patient.name", "/api/patients", "name",
       [](const std::string& t) {
         return json{{"name", t}, {"mass_kg", 70}};
       }},
      {"patient.notes", "/api/patients", "notes",
       [](const std::string& t) {
         return json{{"name", "N.T."}, {"mass_kg", 70}, {"notes", t}};
       }},
      {"session.date", patient_path(id, "/sessions"), "date",
       [](const std::string& t) {
         return json{{"clinician", "C.L."}, {"date", t}};
       }},
      {"session.clinician", patient_path(id, "/sessions"), "clinician",
       [](const std::string& t) {
         return json{{"clinician", t}};
       }},
      {"session.notes", patient_path(id, "/sessions"), "notes",
       [](const std::string& t) {
         return json{{"clinician", "C.L."}, {"notes", t}};
       }},
      {"profile.name", patient_path(id, "/profiles"), "name",
       [](const std::string& t) {
         return json{{"name", t}};
       }},
      {"profile.notes", patient_path(id, "/profiles"), "notes",
       [](const std::string& t) {
         return json{{"name", "p"}, {"notes", t}};
       }},
      {"trial.observations", trial, "first.observations",
       [](const std::string& t) {
         return json{{"preference", "first"}, {"first", {{"observations", t}}}};
       }},
      {"calibration.notes", patient_path(id, "/calibrations"), "notes",
       [](const std::string& t) {
         return json{{"parameter", "push_off_pct"}, {"preferred", "high"}, {"notes", t}};
       }},
  };
  const auto records = [&] {
    return json{c.get("/api/patients").body, c.get(patient_path(id, "/sessions")).body,
                c.get(patient_path(id, "/profiles")).body,
                c.get(trial.substr(0, trial.find("/trials"))).body["trials"],
                c.get(patient_path(id, "/calibrations")).body};
  };
  const json before = records();
  for (const Probe& p : probes) {
    const std::size_t limit = documented.at(p.rule).first;
    Reply over = c.post(p.path, p.body(std::string(limit + 1, 'x')));
    EXPECT_EQ(over.status, 422) << p.rule << " " << over.body.dump();
    EXPECT_EQ(over.body["field"], p.field) << p.rule;
    EXPECT_EQ(over.body["value"], limit + 1) << p.rule;
    EXPECT_EQ(over.body["upper"], limit) << p.rule;
    EXPECT_NE(over.body["error"].get<std::string>().find(p.field), std::string::npos) << p.rule;
    std::vector<std::string> refused = {"ok\x1b[2Jgone"};
    if (!documented.at(p.rule).second) refused.push_back("two\nlines");
    for (const std::string& text : refused) {
      Reply r = c.post(p.path, p.body(text));
      EXPECT_EQ(r.status, 400) << p.rule << " " << r.body.dump();
      EXPECT_EQ(r.body["field"], p.field) << p.rule;
      const std::string error = r.body["error"];
      EXPECT_NE(error.find("control character"), std::string::npos) << error;
      EXPECT_EQ(error.find('\x1b'), std::string::npos) << error;  // quoted escaped, never raw
    }
    EXPECT_EQ(records(), before) << p.rule;
  }
  // At the limit, and free text with newlines and tabs: recorded.
  EXPECT_EQ(c.post("/api/patients", probes[0].body(std::string(200, 'x'))).status, 201);
  EXPECT_EQ(c.post(patient_path(id, "/sessions"), probes[4].body("line one\n\tline two")).status,
            201);
  EXPECT_EQ(c.post(patient_path(id, "/profiles"), probes[5].body(std::string(100, 'x'))).status,
            201);
  std::filesystem::remove_all(dir);
}

/// Bodies are read by the library's one JSON reader: 1e-400 (which a double holds only as 0) and
/// a key given twice, nested or at the top level, are refused naming the field (a 400), not read
/// as 0 or as the last value.
TEST(ServerRecords, NumbersADoubleWouldRoundAndDuplicateKeysAreRefused) {
  const auto dir = fresh_dir("records-numbers");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = new_patient(c);
  const Reply tiny =
      c.post_text(patient_path(id, "/generate"), R"({"parameters":{"push_off_pct":1e-400}})");
  EXPECT_EQ(tiny.status, 400) << tiny.body.dump();
  EXPECT_NE(tiny.body["error"].get<std::string>().find("parameters.push_off_pct"), std::string::npos)
      << tiny.body.dump();
  const Reply twice = c.post_text(patient_path(id, "/generate"),
                                  R"({"parameters":{"push_off_pct":10,"push_off_pct":40}})");
  EXPECT_EQ(twice.status, 400) << twice.body.dump();
  EXPECT_EQ(twice.body["field"], "parameters.push_off_pct") << twice.body.dump();
  // At the top level too: a 400 naming the key, never the last value (60, a valid push-off).
  for (const std::string path : {"/generate", "/profiles"}) {
    const Reply r = c.post_text(patient_path(id, path), R"({"push_off_pct":10,"push_off_pct":60})");
    EXPECT_EQ(r.status, 400) << path << " " << r.body.dump();
    EXPECT_EQ(r.body["field"], "push_off_pct") << path << " " << r.body.dump();
    const std::string error = r.body["error"];
    EXPECT_NE(error.find("push_off_pct: key appears twice"), std::string::npos) << error;
  }
  EXPECT_TRUE(c.get(patient_path(id, "/iterations")).body["iterations"].empty());
  std::filesystem::remove_all(dir);
}

TEST(ServerRecords, ARevealReadsItsBodyBeforeEndingTheBlinding) {
  const auto dir = fresh_dir("records-reveal");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = new_patient(c);
  const Reply created = c.post(patient_path(id, "/assessments"),
                               {{"profile_a", "baseline"}, {"profile_b", "baseline"}, {"trials", 1}});
  ASSERT_EQ(created.status, 201) << created.body.dump();
  const std::string reveal =
      patient_path(id, "/assessments/" + std::to_string(created.body["id"].get<Id>()) + "/reveal");
  for (const std::string& body : {std::string("{"), std::string("[]"), std::string(R"({"x":1})")}) {
    const Reply r = c.post_text(reveal, body);
    EXPECT_EQ(r.status, 400) << body << " " << r.body.dump();
    const Reply a = c.get(reveal.substr(0, reveal.size() - 7));
    EXPECT_EQ(a.body["revealed"], false) << body;
  }
  EXPECT_EQ(c.post(reveal, json::object()).body["revealed"], true);
  std::filesystem::remove_all(dir);
}

TEST(ServerRecords, NoTrialIsStoredAfterTheRevealThatSummarisedWithoutIt) {
  const auto dir = fresh_dir("records-race");
  RunningServer server(options_in(dir));
  Client c = server.client();
  const Id id = new_patient(c);
  int recorded_before_reveal = 0;
  for (int round = 0; round < 60; ++round) {
    const Reply created = c.post(patient_path(id, "/assessments"),
                                 {{"profile_a", "baseline"}, {"profile_b", "baseline"}, {"trials", 1}});
    ASSERT_EQ(created.status, 201);
    const std::string base =
        patient_path(id, "/assessments/" + std::to_string(created.body["id"].get<Id>()));
    Reply recorded, revealed;
    std::thread record([&] {
      Client r = server.client();
      recorded = r.post(base + "/trials/1", {{"preference", "first"}});
    });
    std::thread reveal([&] {
      Client r = server.client();
      revealed = r.post(base + "/reveal", json::object());
    });
    record.join();
    reveal.join();
    ASSERT_EQ(revealed.status, 200);
    // Either the trial was stored first and the summary counts it, or it was refused (409).
    if (recorded.status == 200) {
      ++recorded_before_reveal;
      EXPECT_EQ(revealed.body["summary"]["trials_recorded"], 1) << "round " << round;
    } else {
      EXPECT_EQ(recorded.status, 409) << recorded.body.dump();
      EXPECT_EQ(c.get(base).body["trials"][0]["recorded_utc"], nullptr) << "round " << round;
    }
  }
  std::cout << recorded_before_reveal << " of 60 trials recorded before the reveal\n";
  std::filesystem::remove_all(dir);
}

/// Writes <dir>/walking.csv: the walking trials of two subjects of the synthetic population, data
/// on which no sit-stand model piece can be fitted.
std::string write_walking_only_data(const std::filesystem::path& dir) {
  const std::string full = (dir / "full.csv").string();
  EXPECT_EQ(test::run_cli("data export-csv --out " + full).exit_code, 0);
  std::ifstream in(full);
  std::ofstream out(dir / "walking.csv");
  std::string line;
  std::getline(in, line);
  out << line << '\n';
  while (std::getline(in, line)) {
    const bool subject = line.rfind("AB01,", 0) == 0 || line.rfind("AB02,", 0) == 0;
    const auto first = line.find(',');
    const auto second = line.find(',', first + 1);
    if (subject && line.compare(second + 1, 5, "walk,") == 0) out << line << '\n';
  }
  std::filesystem::remove(full);
  return (dir / "walking.csv").string();
}

TEST(ServerRecords, AnAssessmentCannotHoldAPresetItsDataCannotRealise) {
  const auto dir = fresh_dir("records-walking");
  ServerOptions o = options_in(dir);
  o.data = write_walking_only_data(dir);
  RunningServer server(o);
  Client c = server.client();
  const Id id = new_patient(c);
  const std::string preset = sit_stand_preset();
  ASSERT_FALSE(preset.empty());
  const Reply r = c.post(patient_path(id, "/assessments"),
                         {{"profile_a", "baseline"}, {"profile_b", preset}, {"trials", 1}});
  EXPECT_EQ(r.status, 422) << r.body.dump();
  EXPECT_EQ(r.body["field"].get<std::string>().rfind("profile_b.", 0), 0u) << r.body.dump();
  EXPECT_TRUE(c.get(patient_path(id, "/assessments")).body["assessments"].empty());
  std::filesystem::remove_all(dir);
}

// An assessment created on data that fit both conditions, and the service restarted on data that
// cannot fit one of them: that condition's trial export is the data's limit, a 422 naming the
// profile's parameter, never a server error; the other condition still goes on the leg.
TEST(ServerRecords, ATrialTheDataCannotRealiseAfterARestartIsRefusedNamingTheProfile) {
  const auto dir = fresh_dir("records-restart");
  Id id = 0, assessment = 0;
  {
    RunningServer full(options_in(dir));
    Client c = full.client();
    id = new_patient(c);
    const Reply r =
        c.post(patient_path(id, "/assessments"),
               {{"profile_a", "baseline"}, {"profile_b", sit_stand_preset()}, {"trials", 1}});
    ASSERT_EQ(r.status, 201) << r.body.dump();
    assessment = r.body["id"].get<Id>();
  }
  ServerOptions o = options_in(dir);
  o.data = write_walking_only_data(dir);
  RunningServer walking(o);
  Client c = walking.client();
  const std::string trial =
      patient_path(id, "/assessments/" + std::to_string(assessment) + "/trials/1/export");
  std::vector<int> statuses;
  for (const char* presentation : {"first", "second"}) {
    const Reply r = c.post(trial, {{"presentation", presentation}});
    statuses.push_back(r.status);
    if (r.status != 200) {
      EXPECT_EQ(r.status, 422) << r.body.dump();
      EXPECT_EQ(r.body["field"].get<std::string>().rfind("profile_b.", 0), 0u) << r.body.dump();
    }
  }
  std::sort(statuses.begin(), statuses.end());
  EXPECT_EQ(statuses, (std::vector<int>{200, 422}));  // A (baseline) on the leg, B refused
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::server
