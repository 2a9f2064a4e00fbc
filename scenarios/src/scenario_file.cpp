#include "isim/scenarios/scenario_file.hpp"

#include "isim/base/yaml_archive.hpp"

namespace isim::scenarios {

ScenarioFile LoadScenarioFileFromNode(const YAML::Node& root, const std::string& path) {
  ScenarioFile f;
  f.scenario = LoadScenarioFromNode(root, path);
  f.campaign = LoadCampaign(root, path, f.scenario);
  return f;
}

ScenarioFile LoadScenarioFile(const std::string& path) { return LoadScenarioFileFromNode(LoadYamlNode(path), path); }

Scenario LoadScenario(const std::string& path) { return LoadScenarioFile(path).scenario; }

}  // namespace isim::scenarios
