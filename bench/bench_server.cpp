#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "http/http.hpp"
#include "server.hpp"

// The tuning interface's round trips over loopback, from request to parsed response (gauges and
// plot data included), against a real in-process server with its clinic records on disk:
//   Generate: one parameter changed, refitted, recorded (one SQLite transaction), answered.
//   Preview: the same refit, not recorded (what a moving slider sends).
// Target: generate p95 < 30 ms, so that a slider answers at once. p50/p95 are reported as counters
// (milliseconds).
//   ThousandPatientsTouched: resident memory after 1,000 patients' states were read (each builds
// a tuning session): bounded by the session cap (ServerOptions::max_patient_sessions).

namespace {

using legtune::server::Server;
using legtune::server::ServerOptions;
using nlohmann::json;

struct Fixture {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("legtune-bench-server-" + std::to_string(::getpid()));
  std::unique_ptr<Server> server;
  int port = 0;
  long long patient = 0;

  Fixture() {
    std::filesystem::remove_all(dir);
    ServerOptions o;
    o.port = 0;
    o.db = dir / "clinic.db";
    o.export_dir = dir / "exports";
    server = std::make_unique<Server>(o);
    port = server->start_in_background();
    httplib::Client c("127.0.0.1", port);
    c.set_default_headers({{"Origin", "http://127.0.0.1:" + std::to_string(port)}});
    for (int i = 0; i < 1200; ++i) {
      auto r = c.Get("/api/status");
      if (r && json::parse(r->body)["state"] == "ready") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    auto r = c.Post("/api/patients", R"({"name":"bench","mass_kg":75})", "application/json");
    patient = json::parse(r->body)["id"].get<long long>();
  }
  ~Fixture() {
    server->stop();
    std::filesystem::remove_all(dir);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

void round_trip(benchmark::State& state, const char* endpoint) {
  Fixture& f = fixture();
  httplib::Client c("127.0.0.1", f.port);
  c.set_default_headers({{"Origin", "http://127.0.0.1:" + std::to_string(f.port)}});
  c.set_keep_alive(true);
  c.set_tcp_nodelay(true);
  const std::string path = "/api/patients/" + std::to_string(f.patient) + endpoint;
  std::vector<double> ms;
  std::size_t bytes = 0;
  int k = 0;
  for (auto _ : state) {
    // Alternate the value so every request really refits the ankle stance pieces.
    const json body{{"parameters", {{"push_off_pct", (k++ % 2) != 0 ? 20.0 : 25.0}}}};
    const auto start = std::chrono::steady_clock::now();
    auto r = c.Post(path.c_str(), body.dump(), "application/json");
    const json reply = json::parse(r->body);
    benchmark::DoNotOptimize(reply);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(elapsed);
    ms.push_back(1e3 * elapsed);
    bytes = r->body.size();
    if (r->status != 200) state.SkipWithError("request failed");
  }
  state.counters["p50_ms"] = percentile(ms, 0.50);
  state.counters["p95_ms"] = percentile(ms, 0.95);
  state.counters["response_kB"] = static_cast<double>(bytes) / 1024.0;
}

void BM_GenerateRoundTrip(benchmark::State& state) {
  round_trip(state, "/generate");
}
void BM_PreviewRoundTrip(benchmark::State& state) {
  round_trip(state, "/preview");
}

/// The resident memory the server stays under with the default patient-session cap (MB).
constexpr long long kPatientMemoryBoundMB = 500;

long long rss_kB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6));
  return -1;
}

/// 1,000 patients created and each one's state read (which builds its tuning session) on a
/// server of its own: the resident memory must stay near the session cap's worth, not grow by a
/// session per patient. Counters: RSS before the first patient and after the last (MB), and the
/// sessions held in memory at the end.
void BM_ThousandPatientsTouched(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("legtune-bench-patients-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  ServerOptions o;
  o.port = 0;
  o.db = dir / "clinic.db";
  o.export_dir = dir / "exports";
  Server server(o);
  const int port = server.start_in_background();
  httplib::Client c("127.0.0.1", port);
  c.set_default_headers({{"Origin", "http://127.0.0.1:" + std::to_string(port)}});
  c.set_keep_alive(true);
  for (int i = 0; i < 1200; ++i) {
    auto r = c.Get("/api/status");
    if (r && json::parse(r->body)["state"] == "ready") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const long long before = rss_kB();
  long long peak = before;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      auto created =
          c.Post("/api/patients", R"({"name":"memory","mass_kg":75})", "application/json");
      const auto id = json::parse(created->body)["id"].get<long long>();
      auto r = c.Get(("/api/patients/" + std::to_string(id)).c_str());
      if (!r || r->status != 200) state.SkipWithError("request failed");
      peak = std::max(peak, rss_kB());
    }
  }
  state.counters["rss_before_MB"] = static_cast<double>(before) / 1024.0;
  state.counters["rss_after_MB"] = static_cast<double>(rss_kB()) / 1024.0;
  state.counters["rss_peak_MB"] = static_cast<double>(peak) / 1024.0;
  state.counters["sessions"] = static_cast<double>(server.patient_sessions_in_memory());
  // The bound docs/safety.md states for the default session cap.
  if (peak > kPatientMemoryBoundMB * 1024) {
    const std::string why = "resident memory peaked at " + std::to_string(peak / 1024) +
                            " MB, past the stated " + std::to_string(kPatientMemoryBoundMB) +
                            " MB bound";
    state.SkipWithError(why.c_str());
  }
  server.stop();
  std::filesystem::remove_all(dir);
}

BENCHMARK(BM_GenerateRoundTrip)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(300);
BENCHMARK(BM_PreviewRoundTrip)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(300);
BENCHMARK(BM_ThousandPatientsTouched)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
