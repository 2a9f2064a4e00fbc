// interceptsim report DIR [--run best|median|worst|N ...] [--method MDIR ...] [--python PY]
// The HTML report of a campaign folder written by `interceptsim batch`: DIR/report.html with its
// figures under DIR/report/, drawn by the reports/ package (isim_reports.campaign_report) from
// the result files alone. Prints the path of report.html. Unusable input (missing folder,
// runs.csv or summary.json, a malformed file) exits 2 with the Python side's message naming the
// file; nothing is written then.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "reports_plot.hpp"
#include "isim/base/errors.hpp"

namespace {

struct ReportOptions {
  std::string dir;
  std::vector<std::string> runs;     // best | median | worst | run index
  std::vector<std::string> methods;  // verify/particle output folders
  std::string python = "/usr/bin/python3";
};

isim::cli::Registrar reg{
    "report",
    "HTML report of a campaign folder: DIR/report.html, figures in DIR/report/ (reads result files only)",
    [](CLI::App* app) {
      auto o = std::make_shared<ReportOptions>();
      app->add_option("dir", o->dir, "Campaign folder written by `interceptsim batch`")->required();
      app->add_option("--run", o->runs,
                      "Extra per-run figures besides best, median and worst: best, median, worst or a "
                      "run index (several allowed)");
      app->add_option("--method", o->methods,
                      "A verify/particle output folder whose D maps to include (DIR/verify and "
                      "DIR/particle are included when present)");
      app->add_option("--python", o->python, "Interpreter with matplotlib and jinja2")->capture_default_str();
      return [o]() -> int {
        namespace fs = std::filesystem;
        std::vector<std::string> args = {o->dir, "--quiet"};
        for (const auto& r : o->runs) args.insert(args.end(), {"--run", r});
        for (const auto& m : o->methods) args.insert(args.end(), {"--method", m});
        if (::access(o->python.c_str(), X_OK) != 0)
          throw std::runtime_error("cannot run the Python interpreter '" + o->python +
                                   "' (Debian: apt-get install python3-matplotlib python3-jinja2, or pass --python)");
        const int status = isim::cli::RunReportsModule(o->python, "campaign_report", args);
        if (status == 2)
          throw isim::InputError("report: " + o->dir + " cannot be reported on (see the message above)");
        if (status == 3)
          throw std::runtime_error("the report needs matplotlib and jinja2 for " + o->python +
                                   " (Debian: apt-get install python3-matplotlib python3-jinja2)");
        if (status != 0)
          throw std::runtime_error("report failed: " + o->python +
                                   " -m isim_reports.campaign_report exited with status " + std::to_string(status));
        const fs::path html = fs::path(o->dir) / "report.html";
        if (!fs::exists(html)) throw std::runtime_error("the report did not produce " + html.string());
        std::cout << html.string() << "\n";
        return 0;
      };
    }};

}  // namespace
