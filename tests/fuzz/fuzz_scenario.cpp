// Fuzz target: a scenario file's text through what `interceptsim run` and `batch` do with it:
// YAML parse, LoadScenarioFromNode (schema + validation), LoadCampaign (the campaign section),
// PlanRun + ScenarioForRun for a few run indices (each sampled scenario is validated), and the
// resolved scenario read back (ResolvedScenarioYaml is what a run records to be replayed).
//
// Bad input must end in isim::InputError; any other exception escaping (std::out_of_range,
// YAML::Exception, isim::InvariantError, ...), a crash, a sanitizer report or a broken property
// below is a bug.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "fuzz_check.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario.hpp"

namespace {

namespace sc = isim::scenarios;

// Inside the source tree's scenarios/, so `vehicle: vehicles/paper_quad.yaml` resolves as it
// does for the shipped files. The file itself is never read.
const std::string kPath = std::string(ISIM_SOURCE_DIR) + "/scenarios/fuzz_input.yaml";

std::string Body(const std::string& resolved) { return resolved.substr(resolved.find('\n')); }

void CheckResolvedRoundTrip(const sc::Scenario& s) {
  const std::string text = sc::ResolvedScenarioYaml(s);
  std::string again;
  try {
    const sc::Scenario back = sc::LoadScenarioFromNode(isim::ParseYamlText(text, kPath), kPath);
    again = sc::ResolvedScenarioYaml(back);
  } catch (const isim::InputError& e) {
    ISIM_FUZZ_REQUIRE(false, e.what());  // a valid scenario's resolved form must load
  }
  ISIM_FUZZ_REQUIRE(Body(text) == Body(again), "the resolved scenario does not reload to itself");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sc::Scenario base;
  sc::CampaignSpec c;
  try {
    const YAML::Node root = isim::ParseYamlText(text, kPath);
    base = sc::LoadScenarioFromNode(root, kPath);
    c = sc::LoadCampaign(root, kPath, base);
  } catch (const isim::InputError&) {
    return 0;
  }
  CheckResolvedRoundTrip(base);
  const int total = c.total_runs();
  ISIM_FUZZ_REQUIRE(total >= 1 && total <= 10000000, "LoadCampaign accepted a run count out of [1, 10^7]");
  const int some = static_cast<int>(std::hash<std::string>{}(text) % static_cast<std::size_t>(total));
  for (const int index : {0, total - 1, some}) {
    const sc::RunSpec r = sc::PlanRun(c, index);
    ISIM_FUZZ_REQUIRE(r.values.size() == c.vary.size(), "one sampled value per vary entry");
    ISIM_FUZZ_REQUIRE(r.cell >= 0 && r.cell < c.cells(), "the run's grid cell exists");
    try {
      (void)sc::ScenarioForRun(base, c, r);
    } catch (const isim::InputError&) {
      // Sampled values out of the scenario's valid range: reported, as the batch runner does.
    }
  }
  return 0;
}
