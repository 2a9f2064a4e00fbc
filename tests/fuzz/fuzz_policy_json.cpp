// Fuzz target: a policy file's JSON text through what its readers do with it: ParsePolicyJson
// (the loader of LoadPolicyFile and of paper_nn scenarios), the paper_nn command (two networks
// x and y evaluated), each network's evaluator, the training config `verify` and `particle`
// rebuild from it (ConfigFromPolicy), and the file as `train` writes it read back.
//
// Bad input must end in isim::InputError; any other exception escaping (nlohmann::json
// type_error, isim::InvariantError, ...), a crash, a sanitizer report or a broken property
// below is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "fuzz_check.hpp"
#include "isim/base/errors.hpp"
#include "isim/policy/method/mlp.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/policy_file.hpp"

namespace {

namespace m = isim::policy::method;

bool SameSpec(const m::MlpSpec& a, const m::MlpSpec& b) {
  if (a.name != b.name || a.input_names != b.input_names || a.output_names != b.output_names ||
      a.activation != b.activation || a.layers.size() != b.layers.size())
    return false;
  for (std::size_t l = 0; l < a.layers.size(); ++l)
    if (a.layers[l].weight != b.layers[l].weight || a.layers[l].bias != b.layers[l].bias) return false;
  return a.input_offset == b.input_offset && a.input_scale == b.input_scale &&
         a.output_offset == b.output_offset && a.output_scale == b.output_scale;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  m::PolicyFile f;
  try {
    f = m::ParsePolicyJson(text, "fuzz.json");
  } catch (const isim::InputError&) {
    return 0;
  }
  ISIM_FUZZ_REQUIRE(!f.networks.empty(), "a parsed policy file has networks");

  // Written as `train` writes it, it reads back to the same networks.
  const std::string dumped = m::DumpPolicyJson(m::PolicyFileToJson(f));
  try {
    const m::PolicyFile back = m::ParsePolicyJson(dumped, "fuzz-rewritten.json");
    ISIM_FUZZ_REQUIRE(back.networks.size() == f.networks.size(), "rewritten file has the same networks");
    for (const auto& [name, spec] : f.networks)
      ISIM_FUZZ_REQUIRE(back.networks.count(name) && SameSpec(spec, back.networks.at(name)),
                        "rewritten network differs");
  } catch (const isim::InputError& e) {
    ISIM_FUZZ_REQUIRE(false, e.what());
  }

  for (const auto& [name, spec] : f.networks) {
    m::MlpEvaluator eval(spec);  // validated by the loader: must not throw
    const Eigen::VectorXd x = Eigen::VectorXd::Zero(spec.input_dim());
    ISIM_FUZZ_REQUIRE(eval.Eval(x).size() == spec.output_dim(), "evaluator output size");
    const Eigen::MatrixXd batch = Eigen::MatrixXd::Ones(spec.input_dim(), 2);
    ISIM_FUZZ_REQUIRE(eval.EvalBatch(batch).cols() == 2, "batch evaluator output size");
  }
  try {
    m::IbvsNetworkPolicy net(f);  // what a paper_nn scenario builds
    (void)net.Command(0.1, -0.2, 5.0, 10.0);
  } catch (const isim::InputError&) {
  }
  try {
    (void)m::ConfigFromPolicy(f);  // what `verify` and `particle` start from
  } catch (const isim::InputError&) {
  }
  return 0;
}
