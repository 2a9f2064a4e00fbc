"""isim_rl: reinforcement learning on InterceptSim's closed loop, starting from the paper's
controller. actor: the paper's two tanh networks as a Gaussian PyTorch policy, read from and
written back to the policy-file format; ppo: PPO over interceptsim.VectorInterceptEnv;
evaluate: deterministic evaluation on a held-out campaign; `python3 -m isim_rl`: the CLI."""
from .actor import PaperActor, from_policy_json, random_init, to_policy_json
from .evaluate import EVAL_SEED, Evaluator, wilson_interval  # evaluate.evaluate: the module keeps its name
from .ppo import PPOConfig, Critic, gae, train

__all__ = ["PaperActor", "from_policy_json", "random_init", "to_policy_json", "EVAL_SEED", "Evaluator",
           "wilson_interval", "PPOConfig", "Critic", "gae", "train"]
