// Fault injection against the built program: kill -9 at random moments of a profile save, of
// `fit --out` and of `export`, and a full disk (a file-size limit, RLIMIT_FSIZE) during a save.
// Whatever the moment, the file or package on disk is the old one or the new one and it
// validates; no temporary is left where a loader or a user would see it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "legtune/core/atomic_file.hpp"
#include "legtune/core/error.hpp"
#include "legtune/io/model_file.hpp"
#include "legtune/io/profile_file.hpp"
#include "legtune/package/controller_package.hpp"
#include "support/temp_dir.hpp"

namespace legtune {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using test::TempDir;

struct ProgramRun {
  int exit_code = -1;  ///< -1: killed
  std::string stderr_text;
};

/// Runs the program with `args`; kills it with SIGKILL after `kill_after` unless it ends first.
/// `file_size_limit` > 0 sets RLIMIT_FSIZE in the child; the program itself ignores SIGXFSZ, so
/// its writes fail with EFBIG as on a full disk (instead of it being killed).
ProgramRun run_program(const std::vector<std::string>& args, const fs::path& err_file,
                std::chrono::microseconds kill_after = std::chrono::microseconds::max(),
                rlim_t file_size_limit = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (file_size_limit > 0) {
      const rlimit limit{file_size_limit, file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &limit);
      ::signal(SIGXFSZ, SIG_DFL);  // as a shell with `ulimit -f` leaves it
    }
    const int out = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv{const_cast<char*>(LEGTUNE_CLI_PATH)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(LEGTUNE_CLI_PATH, argv.data());
    ::_exit(127);
  }
  ProgramRun run;
  const auto deadline = kill_after == std::chrono::microseconds::max()
                            ? Clock::time_point::max()
                            : Clock::now() + kill_after;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (Clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.stderr_text = file_size_limit > 0 || run.exit_code > 0 ? read_file(err_file) : "";
  return run;
}

/// How long one uninterrupted run takes (the median of three).
std::chrono::microseconds duration_of(const std::vector<std::string>& args, const fs::path& err) {
  std::vector<std::chrono::microseconds> t;
  for (int i = 0; i < 3; ++i) {
    const auto start = Clock::now();
    EXPECT_EQ(run_program(args, err).exit_code, 0) << read_file(err);
    t.push_back(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start));
  }
  std::sort(t.begin(), t.end());
  return t[1];
}

/// Names in `dir` a user or loader would see, other than `expected` (hidden temporaries start
/// with '.', which `ls` and every legtune loader skip).
std::vector<std::string> visible_strays(const fs::path& dir, const std::vector<std::string>& expected) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".")) continue;
    if (std::find(expected.begin(), expected.end(), name) == expected.end()) out.push_back(name);
  }
  return out;
}

std::size_t all_entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

/// How many runs to kill: at least `min` whatever the machine's speed (a sanitized build is ten
/// times slower than a release one), and more, up to `max`, while `budget` lasts.
struct KillRuns {
  int min;
  int max;
  std::chrono::seconds budget;
};

/// Kills runs of the command `make_args(i)` at uniform random moments in [0, 1.3 × its duration],
/// checking `check(i)` after each; returns how many were killed.
template <class MakeArgs, class Check>
int kill_at_random_moments(KillRuns count, const fs::path& err, MakeArgs make_args, Check check,
                           unsigned seed) {
  const auto t = duration_of(make_args(0), err);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<long> moment(0, static_cast<long>(1.3 * static_cast<double>(t.count())));
  const auto start = Clock::now();
  int done = 0;
  while (done < count.max && (done < count.min || Clock::now() - start < count.budget)) {
    run_program(make_args(done), err, std::chrono::microseconds(moment(rng)));
    check(done);
    ++done;
    if (::testing::Test::HasFatalFailure()) break;
  }
  return done;
}

TEST(FaultInjection, KilledProfileSaveLeavesTheOldOrTheNewProfile) {
  TempDir dir;
  const fs::path file = dir / "p.json";
  const fs::path err = dir / ".err";
  ASSERT_EQ(run_program({"profile", "new", file.string()}, err).exit_code, 0);
  auto args = [&](int i) {
    return std::vector<std::string>{"profile", "set", file.string(),
                                    "push_off_pct=" + std::to_string(10 + 10 * (i % 2))};
  };
  int completed = 0;  // runs whose new value was on disk after the kill
  const int runs = kill_at_random_moments(
      {.min = 40, .max = 300, .budget = std::chrono::seconds(12)}, err, args,
      [&](int i) {
        tuning::Profile p;
        ASSERT_NO_THROW(p = io::load_profile(file)) << "run " << i;
        const double v = p.parameters.push_off_pct;
        EXPECT_TRUE(v == 0.0 || v == 10.0 || v == 20.0) << v;
        completed += v == 10.0 + 10.0 * (i % 2);
        EXPECT_TRUE(visible_strays(dir.path(), {"p.json"}).empty()) << "run " << i;
      },
      11);
  // About 250 runs fit the budget in a release build on a lightly loaded 2-core machine.
  // The next save removes what killed writers left behind.
  ASSERT_EQ(run_program(args(1), err).exit_code, 0);
  EXPECT_EQ(all_entries(dir.path()), 2u) << "only p.json and the test's .err";
  std::printf("[ profile set ] %d runs killed at random moments: %d had written the new profile, "
              "%d left the old one\n",
              runs, completed, runs - completed);
  EXPECT_GT(completed, 0);  // the kills spanned the write, not only the start-up
  EXPECT_LT(completed, runs);
}

TEST(FaultInjection, KilledExportLeavesTheOldOrTheNewPackage) {
  TempDir dir;
  const fs::path model = dir / "model.json", pkg = dir / "pkg", err = dir / ".err";
  ASSERT_EQ(run_program({"fit", "--out", model.string()}, err).exit_code, 0) << read_file(err);
  auto args = [&](int i) {
    return std::vector<std::string>{"export", "--model", model.string(), "--out", pkg.string(),
                                    "--mass", i % 2 ? "80" : "70"};
  };
  ASSERT_EQ(run_program(args(0), err).exit_code, 0);
  int completed = 0;
  const int runs = kill_at_random_moments(
      {.min = 30, .max = 300, .budget = std::chrono::seconds(12)}, err, args,
      [&](int i) {
        package::LoadedPackage p;
        ASSERT_NO_THROW(p = package::read_controller_package(pkg)) << "run " << i;
        const double mass = p.model->user_mass_kg;
        EXPECT_TRUE(mass == 70.0 || mass == 80.0) << mass;
        completed += mass == (i % 2 ? 80.0 : 70.0);
        EXPECT_TRUE(visible_strays(dir.path(), {"model.json", "pkg"}).empty()) << "run " << i;
        EXPECT_TRUE(visible_strays(pkg, {"model.bin", "manifest.json"}).empty()) << "run " << i;
      },
      12);
  // About 150 runs fit the budget in a release build on a lightly loaded 2-core machine.
  ASSERT_EQ(run_program(args(1), err).exit_code, 0);
  EXPECT_EQ(all_entries(dir.path()), 3u) << "model.json, pkg and the test's .err";
  std::printf("[ export ] %d runs killed at random moments: %d had written the new package, %d "
              "left the old one\n",
              runs, completed, runs - completed);
  EXPECT_GT(completed, 0);
  EXPECT_LT(completed, runs);
}

TEST(FaultInjection, KilledFitLeavesTheOldOrTheNewModelFile) {
  TempDir dir;
  const fs::path model = dir / "model.json", profile = dir / "p.json", err = dir / ".err";
  ASSERT_EQ(run_program({"profile", "new", profile.string(), "--preset", "push-off-high"}, err)
                .exit_code,
            0);
  auto args = [&](int i) {
    std::vector<std::string> a{"fit", "--out", model.string()};
    if (i % 2) a.insert(a.end(), {"--profile", profile.string()});
    return a;
  };
  const int runs = kill_at_random_moments(
      {.min = 4, .max = 40, .budget = std::chrono::seconds(15)}, err, args,
      [&](int i) {
        ASSERT_NO_THROW(io::load_model_file(model)) << "run " << i;
        EXPECT_TRUE(visible_strays(dir.path(), {"model.json", "p.json"}).empty()) << "run " << i;
      },
      13);
  // About 14 runs fit the budget in a release build on a lightly loaded 2-core machine.
  std::printf("[ fit --out ] %d runs killed at random moments\n", runs);
}

TEST(FaultInjection, FullDiskDuringSaveIsAClearErrorAndKeepsTheOldFile) {
  TempDir dir;
  const fs::path file = dir / "p.json", model = dir / "model.json", pkg = dir / "pkg",
                 err = dir / ".err";
  ASSERT_EQ(run_program({"profile", "new", file.string()}, err).exit_code, 0);
  const std::string before = read_file(file);
  const ProgramRun set = run_program({"profile", "set", file.string(), "notes=" + std::string(300, 'n')},
                              err, std::chrono::microseconds::max(), 200);
  EXPECT_EQ(set.exit_code, 1);
  EXPECT_NE(set.stderr_text.find(file.string() + ": cannot write file (write: File too large)"),
            std::string::npos)
      << set.stderr_text;
  EXPECT_EQ(read_file(file), before);
  EXPECT_EQ(all_entries(dir.path()), 2u) << "no temporary left behind";

  ASSERT_EQ(run_program({"fit", "--out", model.string()}, err).exit_code, 0);
  const std::string model_before = read_file(model);
  const ProgramRun fit = run_program({"fit", "--out", model.string()}, err,
                              std::chrono::microseconds::max(), 8192);
  EXPECT_EQ(fit.exit_code, 1);
  EXPECT_NE(fit.stderr_text.find("File too large"), std::string::npos) << fit.stderr_text;
  EXPECT_EQ(read_file(model), model_before);

  ASSERT_EQ(run_program({"export", "--model", model.string(), "--out", pkg.string()}, err).exit_code, 0);
  const std::string bin_before = read_file(pkg / "model.bin");
  const ProgramRun exported = run_program({"export", "--model", model.string(), "--out", pkg.string(),
                                    "--mass", "90", "--c-source"},
                                   err, std::chrono::microseconds::max(), 16384);
  EXPECT_EQ(exported.exit_code, 1);
  EXPECT_NE(exported.stderr_text.find("File too large"), std::string::npos) << exported.stderr_text;
  EXPECT_EQ(read_file(pkg / "model.bin"), bin_before);
  EXPECT_EQ(package::read_controller_package(pkg).model->user_mass_kg, 75.0);
  EXPECT_EQ(all_entries(dir.path()), 4u) << "p.json, model.json, pkg, .err and nothing else";
}

}  // namespace
}  // namespace legtune
