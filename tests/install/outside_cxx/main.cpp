// outside_cxx [SCENARIO.yaml]: loads the scenario (default: the installed paper_balloon_15ms),
// flies it once and prints "name <name>", "data_dir <isim::DataDir()>", "termination <reason>"
// and "miss_distance_m <m>". Exit 0 when the run ended and the miss distance is finite, 1 if not,
// 2 on an error.
#include <cmath>
#include <exception>
#include <iostream>
#include <string>

#include "isim/base/data_dir.hpp"
#include "isim/flight/fly.hpp"
#include "isim/scenarios/scenario_file.hpp"

int main(int argc, char** argv) {
  try {
    const std::string path =
        argc > 1 ? argv[1] : std::string(ISIM_INSTALLED_DATA_DIR) + "/scenarios/paper_balloon_15ms.yaml";
    const isim::scenarios::Scenario s = isim::scenarios::LoadScenario(path);
    std::cout << "name " << s.name << "\n" << "data_dir " << isim::DataDir() << "\n";
    isim::flight::InterceptSummary icpt;
    const isim::sim::RunResult r = isim::flight::FlyScenario(s, nullptr, &icpt, 1);
    std::cout << "termination " << isim::sim::TerminationName(r.termination) << "\n"
              << "miss_distance_m " << icpt.miss_distance_m << "\n";
    return icpt.measured && std::isfinite(icpt.miss_distance_m) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "outside_cxx: " << e.what() << "\n";
    return 2;
  }
}
