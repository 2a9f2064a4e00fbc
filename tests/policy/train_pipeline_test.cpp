// The case-study training pipeline (dataset search + LibTorch training -> policy document).
#include <gtest/gtest.h>

#include "isim/policy/method/paper_ibvs.hpp"

namespace isim::policy::method {
namespace {

PaperIbvsConfig ReducedConfig() {
  PaperIbvsConfig c;
  c.seed = 3;
  c.dataset.samples = 3000;
  c.training.epochs = 4;
  c.training.batch_size = 256;
  return c;
}

TEST(TrainPaperIbvs, ReducedPipelineIsReproducibleAndThreadIndependent) {
  PaperIbvsConfig c = ReducedConfig();
  const PaperTrainOutput a = TrainPaperIbvs(c);
  const PaperTrainOutput b = TrainPaperIbvs(c);
  EXPECT_EQ(DumpPolicyJson(a.policy), DumpPolicyJson(b.policy));
  EXPECT_EQ(DatasetToCsv(a.dataset_x, "x"), DatasetToCsv(b.dataset_x, "x"));
  EXPECT_EQ(DatasetToCsv(a.dataset_y, "y"), DatasetToCsv(b.dataset_y, "y"));
  c.threads = 1;  // stored in the config, so compare the networks and datasets
  const PaperTrainOutput s = TrainPaperIbvs(c);
  EXPECT_EQ(s.policy["networks"], a.policy["networks"]);
  EXPECT_EQ(DatasetToCsv(s.dataset_y, "y"), DatasetToCsv(a.dataset_y, "y"));
  c.threads = 2;
  c.seed = 4;
  EXPECT_NE(TrainPaperIbvs(c).policy["networks"], a.policy["networks"]);
  // The file names what it was trained for and carries the loss curves and dataset counts.
  const PolicyFile f = ParsePolicyFile(a.policy, "mem");
  EXPECT_EQ(f.problem["axes"]["y"]["state_names"].size(), 5u);
  EXPECT_EQ(f.training["x"]["loss_curve"].size(), 4u);
  EXPECT_EQ(f.training["x"]["dataset"]["sampled"].get<long long>(), 3000);
  EXPECT_EQ(ConfigFromPolicy(f).seed, 3);
}

}  // namespace
}  // namespace isim::policy::method
