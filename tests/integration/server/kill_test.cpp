// The clinic records survive a SIGKILL of the server while it writes them. The real program
// (`legtune serve`, loopback, ephemeral port) is killed at a random moment while a client keeps
// generating iterations; after every kill the database must pass SQLite's integrity check, hold
// every iteration the server acknowledged (at most one more: the one in flight may have committed
// before its answer was sent), and the restarted server must continue the session from there.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <thread>

#include "api_client.hpp"
#include "clinic/sqlite.hpp"

namespace legtune::server {

using test::Client;
using test::Id;
using test::Reply;
using test::fresh_dir;

namespace {

/// `legtune serve` in a child process; its stdout is read for the port it bound.
class ServeProcess {
 public:
  explicit ServeProcess(const std::filesystem::path& dir) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      const std::string db = (dir / "clinic.db").string(), exports = (dir / "exports").string();
      ::execl(LEGTUNE_CLI_PATH, LEGTUNE_CLI_PATH, "serve", "--host", "127.0.0.1", "--port", "0",
              "--db", db.c_str(), "--export-dir", exports.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = ::fdopen(fds[0], "r");
    char line[512];
    const std::string prefix = "legtune: open http://127.0.0.1:";
    while (port_ == 0 && std::fgets(line, sizeof line, out_) != nullptr) {
      const std::string s = line;
      if (s.rfind(prefix, 0) == 0) port_ = std::stoi(s.substr(prefix.size()));
    }
  }
  ~ServeProcess() {
    kill();
    if (out_ != nullptr) std::fclose(out_);
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  int port() const { return port_; }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = 0;
  }

  /// Waits (bounded) until the baseline is fitted.
  bool ready() const {
    Client c(port_);
    for (int i = 0; i < 1200; ++i) {  // at most 120 s on a loaded machine
      const Reply r = c.get("/api/status");
      if (r.status == 200 && r.body["state"] == "ready") return true;
      if (r.status == 200 && r.body["state"] == "failed") return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  FILE* out_ = nullptr;
};

std::string integrity(const std::filesystem::path& db) {
  sql::Connection c(db.string());
  sql::Statement s(c, "PRAGMA integrity_check");
  return s.step() ? s.text(0) : "(no row)";
}

TEST(ServerKill, ClinicRecordsSurviveSigkillDuringWrites) {
  const auto dir = fresh_dir("kill");
  constexpr int kKills = 5;
  std::mt19937 rng(11);
  Id patient = 0;
  long long acknowledged = 0;  // iterations the server answered 200 for, over all rounds
  long long kills_mid_request = 0;
  for (int round = 0; round <= kKills; ++round) {
    ServeProcess serve(dir);
    ASSERT_GT(serve.port(), 0) << "round " << round << ": no port printed";
    ASSERT_TRUE(serve.ready()) << "round " << round << ": the server did not get ready";
    Client c(serve.port());
    if (round == 0) {
      patient = c.post("/api/patients", {{"name", "K.L."}, {"mass_kg", 72}}).body["id"].get<Id>();
    }
    const std::string base = "/api/patients/" + std::to_string(patient);
    const Reply history = c.get(base + "/iterations");
    ASSERT_EQ(history.status, 200) << history.body.dump();
    const auto stored = static_cast<long long>(history.body["iterations"].size());
    EXPECT_GE(stored, acknowledged) << "round " << round << ": an acknowledged iteration is lost";
    EXPECT_LE(stored, acknowledged + 1) << "round " << round;
    EXPECT_EQ(c.get(base).body["revision"].get<long long>(), stored) << "round " << round;
    acknowledged = stored;
    if (round == kKills) break;

    // Write until killed: each generate is a refit and one transaction in the records.
    std::atomic<bool> stop{false};
    std::atomic<long long> acked{0};
    std::thread writer([&] {
      Client w(serve.port());
      for (int n = 0; !stop; ++n) {
        const Reply r =
            w.post(base + "/generate", {{"parameters", {{"push_off_pct", (n * 7) % 40}}}});
        if (r.status != 200) break;  // the server is gone
        acked = r.body["revision"].get<long long>();
      }
    });
    std::this_thread::sleep_for(
        std::chrono::milliseconds(std::uniform_int_distribution<int>(300, 1500)(rng)));
    serve.kill();
    stop = true;
    writer.join();
    kills_mid_request += 1;
    if (acked > 0) acknowledged = acked;
    ASSERT_EQ(integrity(dir / "clinic.db"), "ok") << "round " << round;
  }
  std::printf("[ server kill ] %lld kills, %lld iterations recorded\n", kills_mid_request,
              acknowledged);
  EXPECT_GT(acknowledged, 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace legtune::server
