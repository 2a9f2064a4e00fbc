// A scenario file as every command reads it: the scenario and its `campaign:` section, both
// validated, so a file is valid or not whichever command reads it (fly, batch, snapshot, ...).
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario.hpp"

namespace isim::scenarios {

struct ScenarioFile {
  Scenario scenario;      // the base scenario (a campaign's runs vary it)
  CampaignSpec campaign;  // one run of the base scenario when the file has no campaign section
};

// Loads and validates every section of the scenario file at `path`; throws InputError naming
// file:line:key.
ScenarioFile LoadScenarioFile(const std::string& path);
// The same from a parsed document; `path` names it in errors and anchors relative paths.
ScenarioFile LoadScenarioFileFromNode(const YAML::Node& root, const std::string& path);

// LoadScenarioFile(path).scenario: the base scenario of a fully validated file.
Scenario LoadScenario(const std::string& path);

}  // namespace isim::scenarios
