// Test-only fault injection: named points in the code where a test can make the process die of
// SIGKILL, so that the crash-and-resume tests interrupt a batch exactly during a run, during a
// row append or halfway through a file write (tests/campaign/crash_resume_test.cpp).
//
// The environment variable ISIM_FAULT=<point>:<n> (n >= 1), read once per process, arms one
// point: its n-th Hit in the process kills the process with SIGKILL (no clean-up, no exit
// handlers: as `kill -9` would). Unset, every point is a no-op (a check of an empty string).
// Points:
//   run     the start of each run a worker thread flies (campaign/src/run_pool.hpp)
//   append  halfway through each append to an AppendFile (a row of runs.csv): half the bytes
//           are written, then the point, then the rest
//   write   halfway through each WriteFileAtomic (traces, summary.json, the runs.csv rewrite
//           of --resume, scenario.resolved.yaml): half the temporary file, the point, the rest
// Not for use outside tests.
#pragma once

namespace isim::fault {

// True when ISIM_FAULT names `point` (writers then split their write in two around the Hit).
bool Armed(const char* point);

// Counts a hit of `point` and, at the n-th hit of the armed point, kills the process (SIGKILL).
void Hit(const char* point);

}  // namespace isim::fault
