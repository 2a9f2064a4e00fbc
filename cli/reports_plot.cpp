#include "reports_plot.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>

#include "isim/base/data_dir.hpp"

extern char** environ;

namespace isim::cli {

int RunReportsModule(const std::string& python, const std::string& module,
                     const std::vector<std::string>& args) {
  if (::access(python.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run the Python interpreter '" + python + "'");
  const std::string reports = DataDir() + "/reports";
  std::vector<std::string> env;
  std::string pythonpath = reports;
  for (char** e = environ; *e; ++e) {
    const std::string kv(*e);
    if (kv.rfind("PYTHONPATH=", 0) == 0) {
      if (kv.size() > 11) pythonpath += ":" + kv.substr(11);
    } else {
      env.push_back(kv);
    }
  }
  env.push_back("PYTHONPATH=" + pythonpath);
  env.push_back("MPLBACKEND=Agg");
  std::vector<std::string> argv_s = {python, "-m", "isim_reports." + module};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  for (auto& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0)
    throw std::runtime_error("cannot start " + python);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw std::runtime_error("waiting for " + python + " failed");
  if (!WIFEXITED(status))
    throw std::runtime_error(python + " -m isim_reports." + module + " did not exit normally");
  return WEXITSTATUS(status);
}

void RunReportsPlot(const std::string& python, const std::string& module,
                    const std::vector<std::string>& args) {
  if (::access(python.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run the plotting interpreter '" + python +
                             "' (install python3-matplotlib, or pass --no-plots)");
  const int status = RunReportsModule(python, module, args);
  if (status == 0) return;
  if (status == 3)
    throw std::runtime_error("plotting needs matplotlib for " + python +
                             " (Debian: apt-get install python3-matplotlib), or pass --no-plots");
  throw std::runtime_error("plotting failed: " + python + " -m isim_reports." + module +
                           " exited with status " + std::to_string(status));
}

}  // namespace isim::cli
