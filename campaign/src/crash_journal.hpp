// The crash journal of a batch (private to campaign/): DIR/crashes.log, one line
// "run <index> signal <number>" for each run during which the process died of a fatal signal.
//
// A plug-in that segfaults (or aborts, or divides by zero) takes the whole process with it: the
// run cannot be contained in-process. What can be done is to remember which run it was, so that
// --resume records that run as run_error instead of flying it again (and crashing again,
// forever). The signal handler only appends one line to the journal, with async-signal-safe
// calls (open, write, close), and then hands the signal on to the action before it (by
// default: the process dies of the signal, as it would have). SIGKILL cannot be caught and
// leaves no line, so a killed campaign's runs are flown again on --resume.
#pragma once

#include <csignal>
#include <map>
#include <string>

#include "isim/campaign/run_one.hpp"

namespace isim::campaign {

// The journal's file name in DIR.
inline constexpr const char* kCrashJournalName = "crashes.log";

// While one lives, SIGSEGV, SIGBUS, SIGFPE, SIGILL and SIGABRT in a thread inside a RunInFlight
// append "run <index> signal <n>\n" to `path` (made absolute here) before going on to the
// previous action. One per process at a time: a second one while the first lives does nothing.
class CrashJournal {
 public:
  explicit CrashJournal(const std::string& path);
  ~CrashJournal();
  CrashJournal(const CrashJournal&) = delete;
  CrashJournal& operator=(const CrashJournal&) = delete;

 private:
  bool installed_ = false;
};

// Marks the calling thread as flying run `index` while it lives.
class RunInFlight {
 public:
  explicit RunInFlight(int index);
  ~RunInFlight();
  RunInFlight(const RunInFlight&) = delete;
  RunInFlight& operator=(const RunInFlight&) = delete;
};

// Gives the calling thread an alternate signal stack while it lives, so that a run overflowing
// its stack (a runaway recursion in a plug-in) still reaches the journal.
class SignalStack {
 public:
  SignalStack();
  ~SignalStack();
  SignalStack(const SignalStack&) = delete;
  SignalStack& operator=(const SignalStack&) = delete;

 private:
  void* mem_ = nullptr;
};

// The runs (< total) the journal at `path` names, with the last signal named for each; nothing
// if there is no journal. Lines that are cut or malformed are skipped.
std::map<int, int> ReadCrashJournal(const std::string& path, int total);

// The row of a run during which the process died of `signal`: run_error, saying so.
RunRecord CrashedRunRecord(const RunSpec& spec, int signal);

}  // namespace isim::campaign
