// Running the reports/ Python package from the CLI: `PYTHON -m isim_reports.<module> ARGS...`
// with PYTHONPATH = <source>/reports (ahead of an inherited PYTHONPATH) and MPLBACKEND=Agg;
// the child's stdout and stderr are the CLI's. Used by verify, particle and report.
#pragma once

#include <string>
#include <vector>

namespace isim::cli {

// Runs the module and returns its exit status. Throws std::runtime_error when `python` is not
// executable, cannot be started or does not exit normally (killed by a signal).
int RunReportsModule(const std::string& python, const std::string& module,
                     const std::vector<std::string>& args);

// RunReportsModule for the plots of a command that can do without them: returns on status 0,
// otherwise throws std::runtime_error whose message suggests --no-plots (status 3: matplotlib
// is missing).
void RunReportsPlot(const std::string& python, const std::string& module,
                    const std::vector<std::string>& args);

}  // namespace isim::cli
