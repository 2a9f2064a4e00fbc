// interceptsim._core: the C++ side of the Python package (pybind11). Scenario files, single runs
// and campaigns, policy files, and the RL environments' cores; the Python layer
// (interceptsim/*.py) gives them their Gymnasium-style faces. Every InputError becomes
// interceptsim.InputError (a ValueError) with the CLI's message; long calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "env_core.hpp"
#include "isim/base/data_dir.hpp"
#include "isim/base/errors.hpp"
#include "isim/campaign/batch.hpp"
#include "isim/flight/fly.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario_file.hpp"
#include "lyapunov_problem.hpp"
#include "to_python.hpp"
#include "vector_core.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
using namespace isim;

namespace {

using python::ToPython;
using python::ToPythonDict;

py::array_t<double> Vector(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The scenario (with the campaign's sampled values when `run` >= 0) and its run seed.
std::pair<scenarios::Scenario, std::uint64_t> RunOf(const scenarios::ScenarioFile& f, int run, std::uint64_t seed) {
  if (run < 0) return {f.scenario, seed};
  if (run >= f.campaign.total_runs())
    throw InputError(f.scenario.source_path + ": run " + std::to_string(run) + " is past the campaign's last (" +
                     std::to_string(f.campaign.total_runs() - 1) + ")");
  const scenarios::RunSpec spec = scenarios::PlanRun(f.campaign, run);
  return {scenarios::ScenarioForRun(f.scenario, f.campaign, spec), spec.seed};
}

py::tuple Fly(const std::string& path, std::uint64_t seed, int run) {
  const scenarios::ScenarioFile f = scenarios::LoadScenarioFile(path);
  auto [s, run_seed] = RunOf(f, run, seed);
  flight::TrajectoryRecorder rec;
  flight::InterceptSummary icpt;
  flight::FlyRecord record;
  record.trajectory = &rec;
  record.intercept = &icpt;
  sim::RunResult r;
  {
    py::gil_scoped_release release;
    r = flight::FlyScenario(s, run_seed, record);
  }
  nlohmann::json result = flight::FlyResultJson(s, r, icpt);
  result["seed"] = run_seed;
  const auto& cols = flight::TrajectoryColumns();
  py::array_t<double> table({static_cast<py::ssize_t>(rec.samples.size()), static_cast<py::ssize_t>(cols.size())});
  for (std::size_t k = 0; k < rec.samples.size(); ++k) flight::TrajectoryRow(rec.samples[k], table.mutable_data(k, 0));
  py::dict traj;
  for (std::size_t c = 0; c < cols.size(); ++c)
    traj[py::str(cols[c])] = table[py::make_tuple(py::slice(0, rec.samples.size(), 1), c)].attr("copy")();
  return py::make_tuple(ToPython(result), traj);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "InterceptSim's C++ core (use the interceptsim package, not this module)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.attr("data_dir") = DataDir();  // where the shipped scenarios and policies are (base/data_dir.hpp)

  // --- scenario files -------------------------------------------------------------------------
  m.def("load_scenario",
        [](const std::string& path) {
          const scenarios::ScenarioFile f = scenarios::LoadScenarioFile(path);
          py::dict d;
          d["name"] = f.scenario.name;
          d["description"] = f.scenario.description;
          d["path"] = f.scenario.source_path;
          d["policy"] = f.scenario.policy.type();
          d["sensor"] = f.scenario.sensor.source;
          d["runs"] = f.campaign.total_runs();
          d["cells"] = f.campaign.cells();
          d["campaign_seed"] = f.campaign.seed;
          py::list vary;
          for (const auto& v : f.campaign.vary) vary.append(py::make_tuple(v.path, v.kind, v.values));
          d["vary"] = vary;
          d["resolved_yaml"] = scenarios::ResolvedScenarioYaml(f.scenario);
          return d;
        },
        py::arg("path"));
  m.def("resolve_run",
        [](const std::string& path, int run) {
          const scenarios::ScenarioFile f = scenarios::LoadScenarioFile(path);
          auto [s, seed] = RunOf(f, run, 1);
          return py::make_tuple(scenarios::ResolvedScenarioYaml(s), seed);
        },
        py::arg("path"), py::arg("run"));

  // --- runs and campaigns -----------------------------------------------------------------------
  m.def("fly", &Fly, py::arg("path"), py::arg("seed") = 1, py::arg("run") = -1);
  m.def("batch",
        [](const std::string& path, const std::string& out_dir, int runs, int jobs, bool resume, bool traces) {
          campaign::BatchOptions o;
          o.scenario_path = path;
          o.out_dir = out_dir;
          o.runs_override = runs;
          o.jobs = jobs;
          o.resume = resume;
          o.traces = traces;
          o.progress = false;
          campaign::CampaignSummary s;
          {
            py::gil_scoped_release release;
            s = campaign::RunBatch(o);
          }
          return ToPythonDict(s);
        },
        py::arg("path"), py::arg("out_dir"), py::arg("runs") = 0, py::arg("jobs") = 0, py::arg("resume") = false,
        py::arg("traces") = false);

  m.def("fly_runs_native",
        [](const std::string& path, std::uint64_t seed, int count) {
          const scenarios::ScenarioFile f = scenarios::LoadScenarioFile(path);
          scenarios::CampaignSpec c = f.campaign;
          c.seed = seed;
          double seconds = 0.0;
          {
            py::gil_scoped_release release;
            const auto t0 = std::chrono::steady_clock::now();
            for (int i = 0; i < count; ++i)
              campaign::FlyRun(f.scenario, c, scenarios::PlanRun(c, i % c.total_runs()));
            seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          }
          return seconds;
        },
        py::arg("path"), py::arg("seed"), py::arg("count"),
        "Wall seconds to fly campaign runs 0..count-1 (campaign seed `seed`) in C++ on this thread, "
        "as `batch` flies them (no trace): the reference of the environments' benchmark");

  // --- policy files ---------------------------------------------------------------------------
  py::class_<policy::method::PolicyFile, std::shared_ptr<policy::method::PolicyFile>>(m, "PolicyFile")
      .def(py::init([](const std::string& path) {
             return std::make_shared<policy::method::PolicyFile>(policy::method::LoadPolicyFile(path));
           }),
           py::arg("path"))
      .def_readonly("source", &policy::method::PolicyFile::source)
      .def_property_readonly("json", [](const policy::method::PolicyFile& f) {
        return ToPython(policy::method::PolicyFileToJson(f));
      })
      .def(
          "command",
          [](const policy::method::PolicyFile& f, py::array_t<double, py::array::c_style | py::array::forcecast> x) {
            if (x.ndim() != 2 || x.shape(1) != 4)
              throw InputError("command: inputs must have shape (N, 4): pbar_x, pbar_y, v_z_mps, c_z_m");
            policy::method::IbvsNetworkPolicy net(f);
            py::array_t<double> out({x.shape(0), static_cast<py::ssize_t>(2)});
            auto in = x.unchecked<2>();
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < x.shape(0); ++i) {
              const Eigen::Vector2d v = net.Command(in(i, 0), in(i, 1), in(i, 2), in(i, 3));
              o(i, 0) = v.x();
              o(i, 1) = v.y();
            }
            return out;
          },
          py::arg("inputs"), "The case-study command (v_x, v_y) for rows (pbar_x, pbar_y, v_z, c_z), unclamped");

  python::BindLyapunovProblem(m);

  // --- RL environments --------------------------------------------------------------------------
  py::class_<python::EnvCore>(m, "EnvCore")
      .def(py::init<const std::string&, std::optional<bool>>(), py::arg("path"),
           py::arg("action_normalized") = py::none())
      .def_property_readonly("observation_size", &python::EnvCore::observation_size)
      .def_property_readonly("action_size", &python::EnvCore::action_size)
      .def_property_readonly("observation_low", [](const python::EnvCore& e) { return Vector(e.observation_low()); })
      .def_property_readonly("observation_high", [](const python::EnvCore& e) { return Vector(e.observation_high()); })
      .def_property_readonly("action_low", [](const python::EnvCore& e) { return Vector(e.action_low()); })
      .def_property_readonly("action_high", [](const python::EnvCore& e) { return Vector(e.action_high()); })
      .def_property_readonly("action_scale", [](const python::EnvCore& e) { return Vector(e.action_scale()); })
      .def_property_readonly("action_normalized", &python::EnvCore::action_normalized)
      .def_property_readonly("action_mode", [](const python::EnvCore& e) { return e.rl().action.mode; })
      .def_property_readonly("episode_over", &python::EnvCore::episode_over)
      .def_property_readonly("episode_seed", &python::EnvCore::episode_seed)
      .def("episode_scenario_yaml",
           [](const python::EnvCore& e) { return scenarios::ResolvedScenarioYaml(e.episode_scenario()); })
      .def("reset",
           [](python::EnvCore& e, std::optional<std::uint64_t> seed) {
             py::array_t<double> obs(e.observation_size());
             python::StepInfo info;
             {
               py::gil_scoped_release release;
               info = e.Reset(seed, obs.mutable_data());
             }
             return py::make_tuple(obs, ToPythonDict(info));
           },
           py::arg("seed") = py::none())
      .def("step",
           [](python::EnvCore& e, py::array_t<double, py::array::c_style | py::array::forcecast> action) {
             if (action.ndim() != 1 || action.shape(0) != e.action_size())
               throw InputError("action must have shape (" + std::to_string(e.action_size()) + ",)");
             py::array_t<double> obs(e.observation_size());
             python::StepInfo info;
             {
               py::gil_scoped_release release;
               info = e.Step(action.data(), obs.mutable_data());
             }
             return py::make_tuple(obs, info.reward, info.terminated, info.truncated, ToPythonDict(info));
           },
           py::arg("action"))
      .def("policy_action",
           [](python::EnvCore& e) {
             if (e.episode_over()) throw InputError("policy_action: the episode has ended; reset first");
             std::vector<double> a;
             {
               py::gil_scoped_release release;
               a = e.ScenarioPolicyAction();
             }
             return Vector(a);
           },
           "The action the scenario's own policy takes at this tick (in the action space's terms)")
      .def("frame", [](python::EnvCore& e) -> py::object {
        if (!e.run()) return py::none();
        const cv::Mat& bgr = e.run()->last_frame();
        if (bgr.empty()) return py::none();
        py::array_t<std::uint8_t> rgb({bgr.rows, bgr.cols, 3});
        cv::Mat out(bgr.rows, bgr.cols, CV_8UC3, rgb.mutable_data());
        cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
        return std::move(rgb);
      });

  // The vector core returns Gymnasium 1.x's vector layout (python/interceptsim/env.py has the
  // contract): infos a dict of arrays with "_key" masks (BatchInfoWriter); at a step that ends
  // episodes, same-step autoreset's "final_obs" (an object array of the ended episodes' last
  // observations) and "final_info" (a dict of arrays with masks of their last infos), each with
  // its mask.
  py::class_<python::VectorCore>(m, "VectorCore")
      .def(py::init<const std::string&, int, int, std::optional<bool>>(), py::arg("path"), py::arg("num_envs"),
           py::arg("threads"), py::arg("action_normalized") = py::none())
      .def_property_readonly("num_envs", &python::VectorCore::num_envs)
      .def_property_readonly("threads", &python::VectorCore::threads)
      .def("reset",
           [](python::VectorCore& v, std::optional<std::uint64_t> seed) {
             const int n = v.num_envs(), O = v.env(0).observation_size();
             py::array_t<double> obs({n, O});
             std::vector<python::StepInfo> infos;
             python::BatchInfoWriter batch(n);
             {
               py::gil_scoped_release release;
               v.Reset(seed, obs.mutable_data(), &infos);
               for (int i = 0; i < n; ++i) batch.Add(i, infos[i]);
             }
             return py::make_tuple(obs, batch.Finish());
           },
           py::arg("seed") = py::none())
      .def("policy_actions",
           [](python::VectorCore& v) {
             const int n = v.num_envs(), A = v.env(0).action_size();
             py::array_t<double> out({n, A});
             {
               py::gil_scoped_release release;
               v.PolicyActions(out.mutable_data());
             }
             return out;
           })
      .def("step", [](python::VectorCore& v, py::array_t<double, py::array::c_style | py::array::forcecast> actions) {
        const int n = v.num_envs(), O = v.env(0).observation_size(), A = v.env(0).action_size();
        if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != A)
          throw InputError("actions must have shape (" + std::to_string(n) + ", " + std::to_string(A) + ")");
        py::array_t<double> obs({n, O}), rewards(n);
        py::array_t<bool> terminated(n), truncated(n);
        std::vector<double> final_obs(static_cast<std::size_t>(n) * O, 0.0);
        std::vector<python::StepInfo> infos, final_infos;
        python::BatchInfoWriter batch(n), final_batch(n);
        std::vector<int> ended;
        {
          py::gil_scoped_release release;
          v.Step(actions.data(), obs.mutable_data(), rewards.mutable_data(), terminated.mutable_data(),
                 truncated.mutable_data(), final_obs.data(), &infos, &final_infos);
          const bool* term = terminated.data();
          const bool* trunc = truncated.data();
          for (int i = 0; i < n; ++i) {
            batch.Add(i, infos[i]);
            if (term[i] || trunc[i]) {
              final_batch.Add(i, final_infos[i]);
              ended.push_back(i);
            }
          }
        }
        py::dict d = batch.Finish();
        if (!ended.empty()) {
          py::object fo = py::module_::import("numpy").attr("full")(n, py::none(), "dtype"_a = "O");
          py::array_t<bool> mask(n);
          std::fill(mask.mutable_data(), mask.mutable_data() + n, false);
          for (int i : ended) {
            py::array_t<double> row(O);
            std::copy(final_obs.begin() + static_cast<std::ptrdiff_t>(i) * O,
                      final_obs.begin() + static_cast<std::ptrdiff_t>(i + 1) * O, row.mutable_data());
            fo[py::int_(i)] = row;
            mask.mutable_data()[i] = true;
          }
          d["final_obs"] = fo;
          d["_final_obs"] = mask;
          d["final_info"] = final_batch.Finish();
          d["_final_info"] = mask.attr("copy")();
        }
        return py::make_tuple(obs, rewards, terminated, truncated, d);
      });
}
