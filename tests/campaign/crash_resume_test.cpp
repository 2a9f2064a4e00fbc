// Crash and resume (issue 13, items 5 and 7): a batch killed with SIGKILL at chosen points
// (during a run, halfway through a row, halfway through a trace or another file: the test-only
// ISIM_FAULT points of isim/base/fault_point.hpp) and at random moments, then resumed each time,
// ends byte-identical to an uninterrupted campaign; a full disk (a small tmpfs) stops the batch
// with exit 1, a message naming the file and the system's reason, and whole rows only; a
// plug-in that crashes the process is recorded by --resume as run_error instead of being flown
// again.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/cli_runner.hpp"

extern char** environ;

namespace isim::campaign {
namespace {

namespace fs = std::filesystem;
using isim::testing::Slurp;

const std::string kCli = ISIM_CLI;
const std::string kPaper = std::string(ISIM_SOURCE_DIR) + "/scenarios/paper_balloon_15ms.yaml";

std::string Fresh(const std::string& name) { return isim::testing::FreshPath("isim_crash_", name); }

// A batch process started with `args` (after `batch`), ISIM_FAULT=`fault` when not empty, its
// stdout and stderr to `log`, and no core dump.
pid_t StartBatch(const std::vector<std::string>& args, const std::string& fault, const std::string& log) {
  std::vector<std::string> argv_s = {kCli, "batch"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "ISIM_FAULT=", 11) != 0) env_s.push_back(*e);
  if (!fault.empty()) env_s.push_back("ISIM_FAULT=" + fault);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);  // this test process and so its children: crashes dump no core
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn " << kCli << ": " << std::strerror(rc);
    return -1;
  }
  return pid;
}

int WaitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// How a process ended, for messages: "exit 0", "signal 9".
std::string Describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

// Runs a batch to its end; returns its wait status, its output in *out.
int Batch(const std::vector<std::string>& args, const std::string& fault, std::string* out) {
  const std::string log = ::testing::TempDir() + "/isim_crash_batch_" + std::to_string(::getpid()) + ".log";
  const pid_t pid = StartBatch(args, fault, log);
  if (pid < 0) return -1;
  const int status = WaitFor(pid);
  *out = Slurp(log);
  return status;
}

std::vector<std::string> Args(const std::string& scenario, int runs, int jobs, const std::string& dir,
                              std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {scenario, "--runs", std::to_string(runs), "--jobs", std::to_string(jobs),
                                "--no-progress", "--out", dir};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// The names of the regular files in `dir` (none if it does not exist), sorted.
std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file()) names.push_back(it->path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Whether two files hold the same bytes (on failure: their sizes and the first difference, not
// their contents: traces are tens of kB).
::testing::AssertionResult SameFile(const std::string& a, const std::string& b) {
  const std::string x = Slurp(a), y = Slurp(b);
  if (x == y) return ::testing::AssertionSuccess();
  std::size_t at = 0;
  while (at < x.size() && at < y.size() && x[at] == y[at]) ++at;
  return ::testing::AssertionFailure() << a << " (" << x.size() << " bytes) differs from " << b << " (" << y.size()
                                       << " bytes) from byte " << at;
}

bool IsTemporary(const std::string& name) { return name.find(".tmp.") != std::string::npos; }

// An uninterrupted campaign, flown once per test process for each set of arguments (its
// folder named by the process: ctest runs tests in parallel processes).
const std::string& Reference(const std::string& scenario, int runs, const std::vector<std::string>& extra = {},
                             int jobs = 1) {
  static std::map<std::string, std::string> made;
  std::string key = scenario + " " + std::to_string(runs) + " " + std::to_string(jobs);
  for (const auto& e : extra) key += " " + e;
  auto it = made.find(key);
  if (it != made.end()) return it->second;
  const std::string dir = Fresh("ref_" + std::to_string(::getpid()) + "_" + std::to_string(made.size()));
  std::string out;
  const int status = Batch(Args(scenario, runs, jobs, dir, extra), "", &out);
  EXPECT_EQ(Describe(status), "exit 0") << out;
  return made.emplace(key, dir).first->second;
}

// What an interrupted campaign in `dir` may hold at any moment: runs.csv a byte prefix of the
// uninterrupted one's (whole rows, perhaps part of one more), every trace file whole and equal
// to the uninterrupted one's (temporaries aside), no summary.json before the last row.
void ExpectAnInterruptedState(const std::string& dir, const std::string& ref, const std::string& when) {
  const std::string csv = Slurp(dir + "/runs.csv"), ref_csv = Slurp(ref + "/runs.csv");
  EXPECT_EQ(ref_csv.compare(0, csv.size(), csv), 0) << when << ": runs.csv is not a prefix of the uninterrupted one";
  for (const std::string& name : Files(dir + "/traces")) {
    if (!IsTemporary(name)) {
      EXPECT_TRUE(SameFile(dir + "/traces/" + name, ref + "/traces/" + name)) << when;
    }
  }
  if (fs::exists(dir + "/summary.json")) {
    EXPECT_TRUE(csv == ref_csv) << when << ": summary.json before the last row";
  }
}

// The finished campaign in `dir` is byte-identical to `ref`: runs.csv, summary.json, the same
// trace files with the same bytes, and nothing half-written left anywhere.
void ExpectTheSameCampaign(const std::string& dir, const std::string& ref) {
  EXPECT_TRUE(SameFile(dir + "/runs.csv", ref + "/runs.csv"));
  EXPECT_TRUE(SameFile(dir + "/summary.json", ref + "/summary.json"));
  EXPECT_TRUE(SameFile(dir + "/scenario.resolved.yaml", ref + "/scenario.resolved.yaml"));
  const std::vector<std::string> traces = Files(dir + "/traces");
  EXPECT_EQ(traces, Files(ref + "/traces"));
  for (const std::string& name : traces)
    EXPECT_TRUE(SameFile(dir + "/traces/" + name, ref + "/traces/" + name));
  EXPECT_EQ(Files(dir), Files(ref));
}

// ---------------------------------------------------------------------------------------------
// SIGKILL at chosen points, then --resume; again and again.

// The rows runs.csv in `dir` holds (complete lines after the header).
int RowsIn(const std::string& dir) {
  const std::string csv = Slurp(dir + "/runs.csv");
  const auto lines = static_cast<int>(std::count(csv.begin(), csv.end(), '\n'));
  return std::max(0, lines - 1);
}

// What a kill must have left, to show it struck in the middle of the write it aimed at.
enum class Left { kAnything, kTemporaryInDir, kTemporaryTrace, kCutRow, kTemporarySummary };

struct KillPlan {
  int jobs;
  // ISIM_FAULT of each attempt ("" + Left::kTemporarySummary: halfway through summary.json,
  // whose write number depends on the runs left) and what the kill must have left.
  std::vector<std::pair<std::string, Left>> schedule;
};

void PrintTo(const KillPlan& p, std::ostream* os) { *os << "jobs " << p.jobs; }

class KillAtPoints : public ::testing::TestWithParam<KillPlan> {};

// A process writes scenario.resolved.yaml (write 1), runs.csv (write 2: the header, or on --resume
// the kept rows), then for each run its trace (writes 3, 4, ...) and its row (appends 1, 2, ...),
// and summary.json last.
TEST_P(KillAtPoints, ThenResumedIsByteIdenticalToAnUninterruptedCampaign) {
  const KillPlan& plan = GetParam();
  const int runs = 40;
  const std::string& ref = Reference(kPaper, runs);
  const std::string dir = Fresh("points_j" + std::to_string(plan.jobs));
  for (auto [fault, left] : plan.schedule) {
    if (left == Left::kTemporarySummary) fault = "write:" + std::to_string(2 + (runs - RowsIn(dir)) + 1);
    std::string out;
    const int status = Batch(Args(kPaper, runs, plan.jobs, dir, {"--resume"}), fault, &out);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "ISIM_FAULT=" << fault << ": the batch was not killed (" << Describe(status) << ")\n" << out;
    ExpectAnInterruptedState(dir, ref, "after ISIM_FAULT=" + fault);
    const std::vector<std::string> in_dir = Files(dir), traces = Files(dir + "/traces");
    const std::string csv = Slurp(dir + "/runs.csv");
    const auto temporary_of = [&](const std::string& file) {
      return std::any_of(in_dir.begin(), in_dir.end(),
                         [&](const std::string& n) { return n.rfind(file + ".tmp.", 0) == 0; });
    };
    switch (left) {
      case Left::kTemporaryInDir:
        EXPECT_TRUE(temporary_of("scenario.resolved.yaml") || temporary_of("runs.csv")) << fault;
        break;
      case Left::kTemporaryTrace:
        EXPECT_TRUE(std::any_of(traces.begin(), traces.end(), IsTemporary)) << fault;
        break;
      case Left::kCutRow:
        EXPECT_TRUE(!csv.empty() && csv.back() != '\n') << fault << ": no cut row at the end of runs.csv";
        break;
      case Left::kTemporarySummary:
        EXPECT_TRUE(temporary_of("summary.json")) << fault;
        EXPECT_TRUE(SameFile(dir + "/runs.csv", ref + "/runs.csv")) << fault << ": the summary comes after the last row";
        EXPECT_FALSE(fs::exists(dir + "/summary.json"));
        break;
      case Left::kAnything:
        break;
    }
  }
  std::string out;
  const int status = Batch(Args(kPaper, runs, plan.jobs, dir, {"--resume"}), "", &out);
  ASSERT_EQ(Describe(status), "exit 0") << out;
  ExpectTheSameCampaign(dir, ref);
}

INSTANTIATE_TEST_SUITE_P(
    Schedules, KillAtPoints,
    ::testing::Values(
        KillPlan{1,
                 {{"write:1", Left::kTemporaryInDir},  // halfway through scenario.resolved.yaml: nothing else yet
                  {"run:3", Left::kAnything},          // inside the third run (the header is written)
                  {"append:2", Left::kCutRow},         // halfway through the second row of this process
                  {"write:2", Left::kTemporaryInDir},  // halfway through --resume's rewrite of runs.csv (cut row in it)
                  {"write:5", Left::kTemporaryTrace},  // halfway through the third trace
                  {"", Left::kTemporarySummary}}},     // halfway through summary.json, every row written
        KillPlan{2,
                 {{"write:2", Left::kTemporaryInDir},  // halfway through the header of runs.csv
                  {"append:3", Left::kCutRow},
                  {"write:4", Left::kTemporaryTrace},
                  {"run:6", Left::kAnything},
                  {"append:1", Left::kCutRow},
                  {"", Left::kTemporarySummary}}}),
    [](const ::testing::TestParamInfo<KillPlan>& i) { return "jobs" + std::to_string(i.param.jobs); });

// ---------------------------------------------------------------------------------------------
// SIGKILL at random moments (seeded; the seed is printed: ISIM_CRASH_TEST_SEED=N repeats the
// delays, not the timing), then --resume; at least three kills land inside the campaign.

// Identifies one version of a file: inode, modification time, size (all 0: no file).
struct FileVersion {
  ino_t ino = 0;
  long long mtime_ns = 0, size = 0;
  bool operator==(const FileVersion& o) const { return ino == o.ino && mtime_ns == o.mtime_ns && size == o.size; }
};

FileVersion VersionOf(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return {};
  return {st.st_ino, st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec, static_cast<long long>(st.st_size)};
}

// Waits until the batch `pid` has written runs.csv in `dir` (another version than `before`: the
// outputs are created and the runs begin) or has ended; true in the first case.
bool WaitForRunsCsv(const std::string& dir, const FileVersion& before, pid_t pid) {
  for (;;) {
    const FileVersion now = VersionOf(dir + "/runs.csv");
    if (now.ino != 0 && !(now == before)) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the batch ended before it wrote runs.csv: " << Describe(status);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

TEST(KillAtRandom, ThenResumedIsByteIdenticalToAnUninterruptedCampaign) {
  const int runs = 200, jobs = 2;
  unsigned seed = std::random_device{}();
  if (const char* s = std::getenv("ISIM_CRASH_TEST_SEED")) seed = static_cast<unsigned>(std::strtoul(s, nullptr, 10));
  std::cout << "KillAtRandom: ISIM_CRASH_TEST_SEED=" << seed << std::endl;
  RecordProperty("seed", std::to_string(seed));
  std::mt19937 rng(seed);

  // The uninterrupted campaign, timed from the moment its runs.csv appears (start-up excluded:
  // it is most of a short campaign's time and writes nothing).
  const std::string ref = Fresh("random_ref");
  const std::string log = ::testing::TempDir() + "/isim_crash_random_" + std::to_string(::getpid()) + ".log";
  double runs_s = 0;
  {
    const pid_t pid = StartBatch(Args(kPaper, runs, jobs, ref), "", log);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(WaitForRunsCsv(ref, FileVersion{}, pid));
    const auto t0 = std::chrono::steady_clock::now();
    const int status = WaitFor(pid);
    runs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(Describe(status), "exit 0") << Slurp(log);
  }
  const std::string dir = Fresh("random");
  // Each kill a random time after the outputs are in place, within a quarter of the time the
  // uninterrupted campaign took for the runs still to fly: no attempt can finish before the
  // third kill even if the machine runs up to 4x faster than it did for the reference (these
  // machines drift that much; a bound of a third of the whole campaign once let the third
  // attempt finish first).
  std::uniform_real_distribution<double> fraction(0.0, 0.25);
  int kills = 0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    const FileVersion before = VersionOf(dir + "/runs.csv");
    const int left = runs - (before.ino != 0 ? RowsIn(dir) : 0);
    const pid_t pid = StartBatch(Args(kPaper, runs, jobs, dir, {"--resume"}), "", log);
    ASSERT_GT(pid, 0);
    const double d = fraction(rng) * runs_s * left / runs;
    if (!WaitForRunsCsv(dir, before, pid)) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(d));
    ::kill(pid, SIGKILL);
    const int status = WaitFor(pid);
    const std::string when = "attempt " + std::to_string(attempt) + " (killed " + std::to_string(d) +
                             " s after creating its outputs, with " + std::to_string(RowsIn(dir)) + " rows)";
    std::cout << "KillAtRandom: " << when << std::endl;
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
      ++kills;
      ExpectAnInterruptedState(dir, ref, when);
    } else {
      ASSERT_EQ(Describe(status), "exit 0") << when << "\n" << Slurp(log);
      break;  // it finished first
    }
  }
  EXPECT_GE(kills, 3);
  std::string out;
  ASSERT_EQ(Describe(Batch(Args(kPaper, runs, jobs, dir, {"--resume"}), "", &out)), "exit 0") << out;
  ExpectTheSameCampaign(dir, ref);
}

// ---------------------------------------------------------------------------------------------
// A full disk: a small tmpfs as DIR.

// A tmpfs of `size` mounted on `dir` while it lives (needs root: CAP_SYS_ADMIN).
class Tmpfs {
 public:
  Tmpfs(const std::string& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, ("size=" + size).c_str()) == 0) mounted_ = true;
    else error_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_ && ::umount2(dir_.c_str(), 0) != 0) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }
  bool Resize(const std::string& size) {
    return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_NOSUID | MS_NODEV, ("size=" + size).c_str()) == 0;
  }

 private:
  std::string dir_, error_;
  bool mounted_ = false;
};

struct DiskCase {
  const char* name;
  bool traces;
  const char* size;     // of the tmpfs: room for the start, not for the whole campaign
  const char* failing;  // what the message must name
};

void PrintTo(const DiskCase& c, std::ostream* os) { *os << c.name; }

class FullDisk : public ::testing::TestWithParam<DiskCase> {};

TEST_P(FullDisk, ExitsOneNamingTheFileWithWholeRowsOnlyAndResumesWhenThereIsRoom) {
  const DiskCase& c = GetParam();
  const int runs = 60;
  const std::vector<std::string> extra = c.traces ? std::vector<std::string>{} : std::vector<std::string>{"--no-traces"};
  const std::string& ref = Reference(kPaper, runs, extra);
  const std::string mnt = Fresh(std::string("disk_") + c.name);
  Tmpfs disk(mnt, c.size);
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs on " << mnt << " (" << disk.error() << "; needs root)";
  const std::string dir = mnt + "/out";
  std::vector<std::string> args_resume = extra;
  args_resume.push_back("--resume");

  std::string out;
  const int status = Batch(Args(kPaper, runs, 2, dir, extra), "", &out);
  EXPECT_EQ(Describe(status), "exit 1") << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_NE(out.find(dir + "/" + c.failing), std::string::npos) << out;
  EXPECT_NE(out.find("--resume"), std::string::npos) << out;
  // runs.csv: whole rows only, each with the header's field count, the uninterrupted rows.
  const std::string csv = Slurp(dir + "/runs.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "a cut row at the end of runs.csv";
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto fields = [](const std::string& l) {
    std::size_t n = 1;
    bool quoted = false;
    for (char ch : l) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) ++n;
    }
    return n;
  };
  const std::size_t columns = fields(line);
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(fields(line), columns) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 0);
  EXPECT_LT(rows, runs);
  const std::string ref_csv = Slurp(ref + "/runs.csv");
  EXPECT_EQ(ref_csv.compare(0, csv.size(), csv), 0) << "runs.csv is not a prefix of the uninterrupted one";
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  for (const std::string& name : Files(dir + "/traces")) {
    EXPECT_FALSE(IsTemporary(name)) << "traces/" << name << " left behind";
    if (!IsTemporary(name)) {
      EXPECT_TRUE(SameFile(dir + "/traces/" + name, ref + "/traces/" + name));
    }
  }
  for (const std::string& name : Files(dir)) EXPECT_FALSE(IsTemporary(name)) << name << " left behind";

  // Room again: --resume finishes the same campaign.
  ASSERT_TRUE(disk.Resize("16m")) << std::strerror(errno);
  const int again = Batch(Args(kPaper, runs, 2, dir, args_resume), "", &out);
  ASSERT_EQ(Describe(again), "exit 0") << out;
  ExpectTheSameCampaign(dir, ref);
}

INSTANTIATE_TEST_SUITE_P(Outputs, FullDisk,
                         ::testing::Values(DiskCase{"row", false, "16k", "runs.csv"},
                                           DiskCase{"trace", true, "80k", "traces/run_"}),
                         [](const ::testing::TestParamInfo<DiskCase>& i) { return std::string(i.param.name); });

// ---------------------------------------------------------------------------------------------
// A plug-in that crashes the process.

// The paper scenario flown by a test plug-in (tests/campaign/crash_plugin.c) with `config`.
std::string PluginScenario(const std::string& name, const std::string& plugin, const std::string& config) {
  std::string text = Slurp(kPaper);
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("type: paper_nn", "type: plugin");
  replace("params: {policy_file: policy/networks/paper_ibvs.json}",
          "params: {path: \"" + plugin + "\", config: \"" + config + "\"}");
  const std::string path = ::testing::TempDir() + "/isim_crash_" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// The seed a run's policy instance is created with: FlyScenario seeds the policy with the run's
// seed ^ 0x9e3779b97f4a7c15 (flight/src/fly.cpp); the run's seed is runs.csv's third column.
std::string PolicySeedOfRun(const std::string& runs_csv, int run) {
  std::istringstream in(runs_csv);
  std::string line;
  std::getline(in, line);
  for (int i = 0; std::getline(in, line); ++i) {
    if (i != run) continue;
    std::istringstream f(line);
    std::string run_s, cell, seed;
    std::getline(f, run_s, ',');
    std::getline(f, cell, ',');
    std::getline(f, seed, ',');
    return std::to_string(std::stoull(seed) ^ 0x9e3779b97f4a7c15ULL);
  }
  ADD_FAILURE() << "no run " << run;
  return "0";
}

// The lines of a runs.csv (header first).
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

struct CrashCase {
  const char* kind;  // crash= of the plug-in
  int signal;
  const char* signal_name;
  int runs, run, jobs;  // the campaign's runs, the one that crashes, --jobs
};

void PrintTo(const CrashCase& c, std::ostream* os) { *os << c.kind; }

class CrashingPlugin : public ::testing::TestWithParam<CrashCase> {};

TEST_P(CrashingPlugin, KillsTheBatchAndResumeRecordsTheRunInsteadOfFlyingItAgain) {
  const CrashCase& c = GetParam();
  // The reference: the same campaign with the build of the plug-in that never crashes.
  const std::string ok_scn = PluginScenario(std::string("ok_") + c.kind, ISIM_NOCRASH_PLUGIN, "");
  const std::string& ref = Reference(ok_scn, c.runs);
  const std::vector<std::string> ref_rows = Lines(Slurp(ref + "/runs.csv"));
  ASSERT_EQ(static_cast<int>(ref_rows.size()), c.runs + 1);
  const std::string config = std::string("crash=") + c.kind + " crash_seed=" + PolicySeedOfRun(Slurp(ref + "/runs.csv"), c.run);
  const std::string scn = PluginScenario(std::string("crash_") + c.kind, ISIM_CRASH_PLUGIN, config);
  const std::string dir = Fresh(std::string("plugin_") + c.kind);

  std::string out;
  const int status = Batch(Args(scn, c.runs, c.jobs, dir), "", &out);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == c.signal)
      << "expected death by signal " << c.signal << ", got " << Describe(status) << "\n" << out;
  EXPECT_EQ(Slurp(dir + "/crashes.log"), "run " + std::to_string(c.run) + " signal " + std::to_string(c.signal) + "\n");
  // The rows written before the crash are those of the reference; the crashed run has none.
  const std::vector<std::string> before = Lines(Slurp(dir + "/runs.csv"));
  ASSERT_LE(static_cast<int>(before.size()), c.run + 1);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i], ref_rows[i]) << "line " << i;

  // --resume: goes on past the crashed run (which would crash again if flown) to the end.
  const int resumed = Batch(Args(scn, c.runs, c.jobs, dir, {"--resume"}), "", &out);
  ASSERT_EQ(Describe(resumed), "exit 0") << out;
  const std::vector<std::string> rows = Lines(Slurp(dir + "/runs.csv"));
  ASSERT_EQ(rows.size(), ref_rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<int>(i) == c.run + 1) continue;
    EXPECT_EQ(rows[i], ref_rows[i]) << "line " << i;
  }
  const std::string& crashed = rows[c.run + 1];
  EXPECT_EQ(crashed.rfind(std::to_string(c.run) + ",", 0), 0u) << crashed;
  EXPECT_NE(crashed.find(",run_error,0,"), std::string::npos) << crashed;
  EXPECT_NE(crashed.find("the process died of signal " + std::to_string(c.signal) + " (" + c.signal_name +
                         ") during this run (a crashing plug-in?)"),
            std::string::npos)
      << crashed;
  char trace[32];
  std::snprintf(trace, sizeof trace, "/traces/run_%05d.csv", c.run);
  EXPECT_FALSE(fs::exists(dir + trace)) << "a run_error row has no trace";
  for (int r = 0; r < c.runs; ++r) {
    if (r == c.run) continue;
    std::snprintf(trace, sizeof trace, "/traces/run_%05d.csv", r);
    EXPECT_TRUE(SameFile(dir + trace, ref + trace));
  }
  const auto sum = nlohmann::json::parse(Slurp(dir + "/summary.json"));
  EXPECT_EQ(sum["runs"], c.runs);
  EXPECT_EQ(sum["terminations"]["run_error"], 1);
  // A further --resume finds the campaign complete and changes nothing.
  const std::string csv = Slurp(dir + "/runs.csv");
  ASSERT_EQ(Describe(Batch(Args(scn, c.runs, c.jobs, dir, {"--resume"}), "", &out)), "exit 0") << out;
  EXPECT_TRUE(Slurp(dir + "/runs.csv") == csv) << "a further --resume changed runs.csv";
}

INSTANTIATE_TEST_SUITE_P(Kinds, CrashingPlugin,
                         ::testing::Values(CrashCase{"segv", SIGSEGV, "SIGSEGV", 12, 7, 2},
                                           CrashCase{"stack", SIGSEGV, "SIGSEGV", 5, 2, 1},
                                           CrashCase{"abort", SIGABRT, "SIGABRT", 3, 0, 1}),
                         [](const ::testing::TestParamInfo<CrashCase>& i) { return std::string(i.param.kind); });

}  // namespace
}  // namespace isim::campaign
