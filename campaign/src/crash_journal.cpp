#include "crash_journal.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace isim::campaign {

namespace {

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
constexpr int kNumSignals = sizeof kSignals / sizeof kSignals[0];

// The handler's state: written before the handlers are installed, read-only while they are.
char g_path[PATH_MAX + 1];
struct sigaction g_previous[kNumSignals];
std::atomic<bool> g_active{false};

// The run the calling thread is flying, -1 for none. A thread_local of a library linked into the
// executable (static TLS), so reading it in a signal handler allocates nothing.
thread_local int t_run = -1;

// Appends the decimal digits of v (>= 0) at p; returns the new end.
char* AppendNumber(char* p, long v) {
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v > 0);
  while (n > 0) *p++ = digits[--n];
  return p;
}

char* AppendText(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}

// Async-signal-safe only: open, write, close, sigaction, raise.
extern "C" void OnFatalSignal(int sig, siginfo_t* info, void*) {
  const int saved_errno = errno;
  const int run = t_run;
  if (run >= 0 && g_path[0]) {
    const int fd = ::open(g_path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    if (fd >= 0) {
      char line[64];
      char* p = AppendText(line, "run ");
      p = AppendNumber(p, run);
      p = AppendText(p, " signal ");
      p = AppendNumber(p, sig);
      *p++ = '\n';
      const ssize_t w = ::write(fd, line, static_cast<std::size_t>(p - line));  // one write, O_APPEND
      (void)w;
      ::close(fd);
    }
  }
  // On to the action before the journal (by default: die of the signal). A fault (SIGSEGV of a
  // bad access, ...) happens again when this handler returns, now to that action; a signal that
  // was sent (abort, raise, kill) is sent again.
  for (int i = 0; i < kNumSignals; ++i)
    if (kSignals[i] == sig) ::sigaction(sig, &g_previous[i], nullptr);
  errno = saved_errno;
  if (!info || info->si_code <= 0) ::raise(sig);
}

const char* SignalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    default: return nullptr;
  }
}

}  // namespace

CrashJournal::CrashJournal(const std::string& path) {
  bool expected = false;
  if (!g_active.compare_exchange_strong(expected, true)) return;  // another batch in this process
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).string();  // a plug-in may chdir
  if (ec) abs = path;
  if (abs.size() > PATH_MAX) {
    g_active = false;
    return;
  }
  std::memcpy(g_path, abs.c_str(), abs.size() + 1);
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = OnFatalSignal;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < kNumSignals; ++i) ::sigaction(kSignals[i], &sa, &g_previous[i]);
  installed_ = true;
}

CrashJournal::~CrashJournal() {
  if (!installed_) return;
  for (int i = 0; i < kNumSignals; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  g_path[0] = '\0';
  g_active = false;
}

RunInFlight::RunInFlight(int index) { t_run = index; }
RunInFlight::~RunInFlight() { t_run = -1; }

SignalStack::SignalStack() {
  const std::size_t size = std::max<std::size_t>(SIGSTKSZ, 64 * 1024);
  mem_ = std::malloc(size);
  if (!mem_) return;
  stack_t ss;
  ss.ss_sp = mem_;
  ss.ss_size = size;
  ss.ss_flags = 0;
  if (::sigaltstack(&ss, nullptr) != 0) {
    std::free(mem_);
    mem_ = nullptr;
  }
}

SignalStack::~SignalStack() {
  if (!mem_) return;
  stack_t off;
  std::memset(&off, 0, sizeof off);
  off.ss_flags = SS_DISABLE;
  ::sigaltstack(&off, nullptr);
  std::free(mem_);
}

std::map<int, int> ReadCrashJournal(const std::string& path, int total) {
  std::map<int, int> runs;
  std::ifstream f(path, std::ios::binary);
  if (!f) return runs;
  std::string line;
  while (std::getline(f, line)) {
    if (f.eof()) break;  // no newline: cut
    std::istringstream in(line);
    std::string w1, w2, rest;
    long run = -1, sig = 0;
    if (!(in >> w1 >> run >> w2 >> sig) || w1 != "run" || w2 != "signal" || (in >> rest)) continue;
    if (run < 0 || run >= total || sig <= 0) continue;
    runs[static_cast<int>(run)] = static_cast<int>(sig);
  }
  return runs;
}

RunRecord CrashedRunRecord(const RunSpec& spec, int signal) {
  RunRecord r;
  r.spec = spec;
  r.termination = sim::TerminationReason::kRunError;
  const char* name = SignalName(signal);
  r.message = "the process died of signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "") +
              " during this run (a crashing plug-in?); --resume recorded it from " + kCrashJournalName +
              " instead of flying it again";
  return r;
}

}  // namespace isim::campaign
