// isim_rl._native: the PPO update and the networks' forward passes in C++ (ppo_learner.hpp) for
// isim_rl.ppo and isim_rl.evaluate. Networks cross as dicts of numpy arrays:
//   actor:  {"x": net, "y": net, "log_std": (2,), "v_z_range": (lo, hi), "c_z_range": (lo, hi)}
//           net = {"weights": [out x in, ...], "biases": [(out,), ...], "input_offset": (3,),
//                  "input_scale": (3,), "output_offset": float, "output_scale": float}
//   critic: {"weights": [...], "biases": [...], "obs_offset": (obs,), "obs_scale": (obs,)}
// Batches are numpy arrays of rows (rows x entries), float64. Long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>

#include "ppo_learner.hpp"

namespace py = pybind11;
using namespace isim::rl;

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A (rows x entries) array as an (entries x rows) matrix.
Eigen::MatrixXd Columns(const Rows& a, Eigen::Index entries, const char* what) {
  if (a.ndim() != 2 || (entries > 0 && a.shape(1) != entries))
    throw std::invalid_argument(std::string(what) + ": expected a 2-D array of rows" +
                                (entries > 0 ? " with " + std::to_string(entries) + " entries" : std::string()));
  return Eigen::Map<const RowMajor>(a.data(), a.shape(0), a.shape(1)).transpose();
}

Eigen::VectorXd Vector(const Rows& a, Eigen::Index n, const char* what) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw std::invalid_argument(std::string(what) + ": expected a 1-D array of " + std::to_string(n));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

py::array_t<double> RowsOf(const Eigen::MatrixXd& columns) {
  py::array_t<double> out({columns.cols(), columns.rows()});
  Eigen::Map<RowMajor>(out.mutable_data(), columns.cols(), columns.rows()) = columns.transpose();
  return out;
}

py::array_t<double> ArrayOf(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

Mlp MlpOf(const py::dict& d) {
  const py::list ws = d["weights"], bs = d["biases"];
  if (ws.size() != bs.size() || ws.size() < 1) throw std::invalid_argument("network: weights and biases differ in count");
  Mlp m;
  for (std::size_t l = 0; l < ws.size(); ++l) {
    const Rows w = ws[l].cast<Rows>();
    if (w.ndim() != 2) throw std::invalid_argument("network: a weight must be 2-D (out x in)");
    MlpLayer L;
    L.weight = Eigen::Map<const RowMajor>(w.data(), w.shape(0), w.shape(1));
    L.bias = Vector(bs[l].cast<Rows>(), w.shape(0), "network bias");
    if (l > 0 && L.weight.cols() != m.layers.back().weight.rows())
      throw std::invalid_argument("network: layer sizes do not chain");
    m.layers.push_back(std::move(L));
  }
  return m;
}

py::dict DictOf(const Mlp& m) {
  py::list ws, bs;
  for (const auto& L : m.layers) {
    py::array_t<double> w({L.weight.rows(), L.weight.cols()});
    Eigen::Map<RowMajor>(w.mutable_data(), L.weight.rows(), L.weight.cols()) = L.weight;
    ws.append(w);
    bs.append(ArrayOf(L.bias));
  }
  py::dict d;
  d["weights"] = ws;
  d["biases"] = bs;
  return d;
}

AxisNet AxisOf(const py::dict& d) {
  AxisNet a;
  a.mlp = MlpOf(d);
  if (a.mlp.inputs() != 3 || a.mlp.outputs() != 1) throw std::invalid_argument("an axis network maps 3 inputs to 1 output");
  a.input_offset = Vector(d["input_offset"].cast<Rows>(), 3, "input_offset");
  a.input_scale = Vector(d["input_scale"].cast<Rows>(), 3, "input_scale");
  a.output_offset = d["output_offset"].cast<double>();
  a.output_scale = d["output_scale"].cast<double>();
  return a;
}

PaperActor ActorOf(const py::dict& d) {
  PaperActor a;
  a.x = AxisOf(d["x"].cast<py::dict>());
  a.y = AxisOf(d["y"].cast<py::dict>());
  a.log_std = Vector(d["log_std"].cast<Rows>(), 2, "log_std");
  const auto vz = d["v_z_range"].cast<std::pair<double, double>>(), cz = d["c_z_range"].cast<std::pair<double, double>>();
  a.v_z_lo = vz.first;
  a.v_z_hi = vz.second;
  a.c_z_lo = cz.first;
  a.c_z_hi = cz.second;
  return a;
}

py::dict DictOf(const AxisNet& a) {
  py::dict d = DictOf(a.mlp);
  d["input_offset"] = ArrayOf(a.input_offset);
  d["input_scale"] = ArrayOf(a.input_scale);
  d["output_offset"] = a.output_offset;
  d["output_scale"] = a.output_scale;
  return d;
}

py::dict DictOf(const PaperActor& a) {
  py::dict d;
  d["x"] = DictOf(a.x);
  d["y"] = DictOf(a.y);
  d["log_std"] = ArrayOf(a.log_std);
  d["v_z_range"] = py::make_tuple(a.v_z_lo, a.v_z_hi);
  d["c_z_range"] = py::make_tuple(a.c_z_lo, a.c_z_hi);
  return d;
}

Critic CriticOf(const py::dict& d) {
  Critic c;
  c.mlp = MlpOf(d);
  if (c.mlp.outputs() != 1) throw std::invalid_argument("the critic has 1 output");
  c.obs_offset = Vector(d["obs_offset"].cast<Rows>(), c.mlp.inputs(), "obs_offset");
  c.obs_scale = Vector(d["obs_scale"].cast<Rows>(), c.mlp.inputs(), "obs_scale");
  return c;
}

py::dict DictOf(const Critic& c) {
  py::dict d = DictOf(c.mlp);
  d["obs_offset"] = ArrayOf(c.obs_offset);
  d["obs_scale"] = ArrayOf(c.obs_scale);
  return d;
}

PpoSettings SettingsOf(const py::dict& d) {
  PpoSettings s;
  for (auto [k, v] : d) {
    const std::string key = k.cast<std::string>();
    if (key == "clip_coef") s.clip_coef = v.cast<double>();
    else if (key == "value_coef") s.value_coef = v.cast<double>();
    else if (key == "entropy_coef") s.entropy_coef = v.cast<double>();
    else if (key == "max_grad_norm") s.max_grad_norm = v.cast<double>();
    else if (key == "normalize_advantages") s.normalize_advantages = v.cast<bool>();
    else if (key == "actor_lr") s.actor_lr = v.cast<double>();
    else if (key == "critic_lr") s.critic_lr = v.cast<double>();
    else if (key == "adam_eps") s.adam_eps = v.cast<double>();
    else if (key == "threads") s.threads = v.cast<int>();
    else throw std::invalid_argument("PPO settings: unknown key '" + key + "'");
  }
  return s;
}

}  // namespace

PYBIND11_MODULE(_native, m) {
  m.doc() = "The PPO update and the networks' forward passes in C++ (learning/rl/native)";
  m.def("actor_mean", [](const py::dict& actor, const Rows& obs) {
    const PaperActor a = ActorOf(actor);
    const Eigen::MatrixXd o = Columns(obs, -1, "obs");
    Eigen::MatrixXd mean;
    {
      py::gil_scoped_release release;
      mean = ActorMean(a, o);
    }
    return RowsOf(mean);
  });
  m.def("gaussian_log_prob", [](const Rows& mean, const Rows& log_std, const Rows& act) {
    return ArrayOf(GaussianLogProb(Columns(mean, 2, "mean"), Vector(log_std, 2, "log_std"), Columns(act, 2, "act")));
  });
  py::class_<PaperActor>(m, "Actor")
      .def(py::init([](const py::dict& actor) { return new PaperActor(ActorOf(actor)); }), py::arg("actor"))
      .def("mean", [](const PaperActor& a, const Rows& obs) { return RowsOf(ActorMean(a, Columns(obs, -1, "obs"))); });
  py::class_<PpoLearner>(m, "Learner")
      .def(py::init([](const py::dict& actor, const py::dict& critic, const py::dict& settings) {
             return new PpoLearner(ActorOf(actor), CriticOf(critic), SettingsOf(settings));
           }),
           py::arg("actor"), py::arg("critic"), py::arg("settings"))
      .def("actor_mean", [](const PpoLearner& l, const Rows& obs) {
        return RowsOf(ActorMean(l.actor(), Columns(obs, -1, "obs")));
      })
      .def("values", [](const PpoLearner& l, const Rows& obs) {
        return ArrayOf(CriticValues(l.critic(), Columns(obs, l.critic().obs_offset.size(), "obs")));
      })
      .def_property_readonly("log_std", [](const PpoLearner& l) { return ArrayOf(l.actor().log_std); })
      .def("actor", [](const PpoLearner& l) { return DictOf(l.actor()); })
      .def("critic", [](const PpoLearner& l) { return DictOf(l.critic()); })
      .def("update",
           [](PpoLearner& l, const Rows& obs, const Rows& act, const Rows& logp_old, const Rows& adv, const Rows& ret,
              const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& perms, int minibatches,
              bool train_actor, const py::object& init_mean, const py::object& init_log_std, double kl_coef,
              const py::object& penalty) {
             const Eigen::MatrixXd o = Columns(obs, l.critic().obs_offset.size(), "obs");
             const Eigen::Index B = o.cols();
             const Eigen::MatrixXd a = Columns(act, 2, "act");
             const Eigen::VectorXd lp = Vector(logp_old, B, "logp_old"), A = Vector(adv, B, "adv"), R = Vector(ret, B, "ret");
             if (perms.ndim() != 2 || perms.shape(1) != B) throw std::invalid_argument("perms: expected (epochs, batch)");
             std::vector<std::vector<std::int64_t>> p(perms.shape(0));
             for (py::ssize_t e = 0; e < perms.shape(0); ++e) p[e].assign(perms.data(e, 0), perms.data(e, 0) + B);
             InitAnchor anchor;
             const bool anchored = !init_mean.is_none() && kl_coef > 0;
             if (anchored) {
               anchor.mean = Columns(init_mean.cast<Rows>(), 2, "init_mean");
               if (anchor.mean.cols() != B) throw std::invalid_argument("init_mean: expected (batch, 2)");
               anchor.log_std = Vector(init_log_std.cast<Rows>(), 2, "init_log_std");
               anchor.coef = kl_coef;
             }
             LyapunovPenalty pen;
             if (!penalty.is_none()) {
               const py::dict d = penalty.cast<py::dict>();
               const char* axes[2] = {"x", "y"};
               for (int i = 0; i < 2; ++i) {
                 if (!d.contains(axes[i])) continue;
                 const py::dict t = d[axes[i]].cast<py::dict>();
                 pen.inputs[i] = Columns(t["inputs"].cast<Rows>(), 3, "penalty inputs");
                 const Eigen::Index K = pen.inputs[i].cols();
                 pen.slope[i] = Vector(t["slope"].cast<Rows>(), K, "penalty slope");
                 pen.offset[i] = Vector(t["offset"].cast<Rows>(), K, "penalty offset");
                 pen.weight[i] = Vector(t["weight"].cast<Rows>(), K, "penalty weight");
               }
             }
             PpoStats s;
             {
               py::gil_scoped_release release;
               s = l.Update(o, a, lp, A, R, p, minibatches, train_actor, anchored ? &anchor : nullptr,
                            penalty.is_none() ? nullptr : &pen);
             }
             py::dict d;
             const double n = s.count;
             d["policy_loss"] = s.policy_loss / n;
             d["value_loss"] = s.value_loss / n;
             d["entropy"] = s.entropy / n;
             d["approx_kl"] = s.approx_kl / n;
             d["clip_fraction"] = s.clip_fraction / n;
             d["kl_init"] = s.kl_init / n;
             d["constraint_penalty"] = s.constraint_penalty / n;
             d["count"] = s.count;
             return d;
           },
           py::arg("obs"), py::arg("act"), py::arg("logp_old"), py::arg("adv"), py::arg("ret"), py::arg("perms"),
           py::arg("minibatches"), py::arg("train_actor"), py::arg("init_mean") = py::none(),
           py::arg("init_log_std") = py::none(), py::arg("kl_coef") = 0.0, py::arg("penalty") = py::none())
      .def("set_actor_lr", &PpoLearner::set_actor_lr, py::arg("lr"))
      .def("restore_actor",
           [](PpoLearner& l, const py::dict& actor, bool reset_moments) { l.RestoreActor(ActorOf(actor), reset_moments); },
           py::arg("actor"), py::arg("reset_moments") = true);
  m.def("gaussian_kl", [](const Rows& mean, const Rows& log_std, const Rows& mean0, const Rows& log_std0) {
    return ArrayOf(GaussianKl(Columns(mean, 2, "mean"), Vector(log_std, 2, "log_std"), Columns(mean0, 2, "mean0"),
                              Vector(log_std0, 2, "log_std0")));
  });
}
