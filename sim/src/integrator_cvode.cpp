// SUNDIALS CVODE around the rigid-body dynamics, the adaptive reference: RAII ownership of the
// context, vectors, matrix and solvers; the rotor commands held with CVodeSetStopTime at every
// input change, the rotor states in closed form inside the right-hand side (so it is continuous
// there and CVODE keeps its history: no restart); per-component tolerances; ground contact by
// CVODE's root finder; dense output from CVodeGetDky after each internal step (CV_ONE_STEP).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "integrators.hpp"
#include "isim/base/errors.hpp"

namespace isim::sim {

namespace {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const IntegratorConfig& c, const VehicleParams& p) : cfg_(c), model_(p) {
    Check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(kRigidSize, ctx_);
    out_ = N_VNew_Serial(kRigidSize, ctx_);
    atol_ = N_VNew_Serial(kRigidSize, ctx_);
    ISIM_CHECK(y_ != nullptr && out_ != nullptr && atol_ != nullptr, "N_VNew_Serial failed");
    // Fused vector operations (one pass for CVODE's linear combinations); CVODE's own vectors
    // are clones of y_ and inherit it.
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    N_VConst(0.0, y_);
    if (cfg_.reference) cfg_.cvode_method = "bdf";
    const double scale = cfg_.reference ? 1e-4 : 1.0;
    const double rtol = cfg_.reference ? 1e-11 : cfg_.rtol;
    double* a = N_VGetArrayPointer(atol_);
    for (int i = 0; i < 3; ++i) {
      a[kPos + i] = scale * cfg_.atol.position_m;
      a[kVel + i] = scale * cfg_.atol.velocity_mps;
      a[kRate + i] = scale * cfg_.atol.rate_radps;
    }
    for (int i = 0; i < 4; ++i) a[kQuat + i] = scale * cfg_.atol.quaternion;
    const bool adams = cfg_.cvode_method == "adams";
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
    ISIM_CHECK(mem_ != nullptr, "CVodeCreate failed");
    Check(CVodeInit(mem_, &CvodeIntegrator::Rhs, 0.0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(mem_, &CvodeIntegrator::OnError, this), "CVodeSetErrHandlerFn");
    Check(CVodeSVtolerances(mem_, rtol, atol_), "CVodeSVtolerances");
    Check(CVodeSetMaxNumSteps(mem_, cfg_.max_num_steps), "CVodeSetMaxNumSteps");
    if (cfg_.max_step_s > 0) Check(CVodeSetMaxStep(mem_, cfg_.max_step_s), "CVodeSetMaxStep");
    if (adams) {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      ISIM_CHECK(nls_ != nullptr, "SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    } else {
      A_ = SUNDenseMatrix(kRigidSize, kRigidSize, ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      ISIM_CHECK(A_ != nullptr && ls_ != nullptr, "dense linear solver creation failed");
      Check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
    }
    Check(CVodeRootInit(mem_, 1, &CvodeIntegrator::Ground), "CVodeRootInit");
    int direction = +1;  // p_d - ground_d rising through zero: descending onto the ground
    Check(CVodeSetRootDirection(mem_, &direction), "CVodeSetRootDirection");
  }

  ~CvodeIntegrator() override {
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (y_) N_VDestroy(y_);
    if (out_) N_VDestroy(out_);
    if (atol_) N_VDestroy(atol_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reset(double t, const double* x) override {
    std::memcpy(N_VGetArrayPointer(y_), x, sizeof(double) * kRigidSize);
    std::memcpy(x_, x, sizeof(x_));
    t_ = t;
    needs_reinit_ = true;
  }

  AdvanceStatus Advance(double t_to, const PlantInput& in, double ground_d, const DenseRequest& dense) override {
    if (dense.filled) *dense.filled = 0;
    if (t_to <= t_) return AdvanceStatus::kOk;
    // The interval's input: the rotor command held from the rotor states at its start.
    input_ = in;
    ground_d_ = ground_d;
    t_seg_ = t_;
    std::memcpy(rotor0_, x_ + kRotor, sizeof(rotor0_));
    if (needs_reinit_) {
      AccumulateCounters();
      if (CVodeReInit(mem_, t_, y_) != CV_SUCCESS) return Fail("CVodeReInit failed");
      needs_reinit_ = false;
    }
    if (CVodeSetStopTime(mem_, t_to) != CV_SUCCESS) return Fail("CVodeSetStopTime failed");
    error_.clear();
    // One internal step at a time up to the stop time; after each, the requested times inside
    // it from CVODE's interpolant (CVodeGetDky only reads), so dense output cannot change the
    // steps.
    int next = 0;
    for (long steps = 1;; ++steps) {
      double t_ret = t_;
      if (steps > cfg_.max_num_steps)
        return Fail("CVODE CV_TOO_MUCH_WORK: more than max_num_steps (" + std::to_string(cfg_.max_num_steps) +
                    ") internal steps before t=" + std::to_string(t_to));
      const int flag = CVode(mem_, t_to, y_, &t_ret, CV_ONE_STEP);
      if (flag < 0) {
        std::string msg = std::string("CVODE ") + CVodeGetReturnFlagName(flag) + " at t=" + std::to_string(t_ret);
        if (!error_.empty()) msg += ": " + error_;
        return Fail(msg);
      }
      const bool root = flag == CV_ROOT_RETURN;
      const bool end = flag == CV_TSTOP_RETURN || t_ret >= t_to;
      for (; next < dense.count && (dense.t_s[next] <= t_ret || (end && !root)); ++next) {
        const double t = std::min(dense.t_s[next], t_to);
        if (CVodeGetDky(mem_, t, 0, out_) != CV_SUCCESS) return Fail("CVodeGetDky failed at t=" + std::to_string(t));
        Assemble(N_VGetArrayPointer(out_), t, dense.x + static_cast<std::ptrdiff_t>(next) * kStateSize);
        ++*dense.filled;
      }
      if (root) {
        Assemble(N_VGetArrayPointer(y_), t_ret, x_);
        t_ = t_ret;
        needs_reinit_ = true;  // the runner changes the state at contact
        return AdvanceStatus::kGroundContact;
      }
      if (end) break;
    }
    Assemble(N_VGetArrayPointer(y_), t_to, x_);
    t_ = t_to;
    if (!std::isfinite(x_[kPos + 2])) return Fail("non-finite state");
    return AdvanceStatus::kOk;
  }

  double time() const override { return t_; }
  const double* state() const override { return x_; }
  const std::string& last_error() const override { return error_; }
  long long rhs_evaluations() const override {
    long nfe = 0;
    CVodeGetNumRhsEvals(mem_, &nfe);
    return rhs_acc_ + nfe;
  }
  long long steps() const override {
    long ns = 0;
    CVodeGetNumSteps(mem_, &ns);
    return steps_acc_ + ns;
  }

 private:
  // The rotor states at time t of the current interval (exact first-order response).
  void RotorsAt(double t, double* r) const {
    const double d = std::exp(-(t - t_seg_) / model_.rotor_time_constant_s);
    for (int i = 0; i < 4; ++i) r[i] = RotorResponse(rotor0_[i], input_.u[i], d);
  }
  // A full state from CVODE's rigid-body state at time t (quaternion normalised).
  void Assemble(const double* y, double t, double* x) const {
    std::memcpy(x, y, sizeof(double) * kRigidSize);
    RotorsAt(t, x + kRotor);
    const double n = std::sqrt(x[kQuat] * x[kQuat] + x[kQuat + 1] * x[kQuat + 1] + x[kQuat + 2] * x[kQuat + 2] +
                               x[kQuat + 3] * x[kQuat + 3]);
    if (n > 0)
      for (int i = 0; i < 4; ++i) x[kQuat + i] /= n;
  }
  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    double r[4];
    self->RotorsAt(t, r);
    RigidBodyDynamics(self->model_, N_VGetArrayPointer(y), r, self->input_, N_VGetArrayPointer(ydot));
    for (int i = 0; i < kRigidSize; ++i)
      if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: CVODE retries
    return 0;
  }
  static int Ground(realtype, N_Vector y, realtype* g, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    g[0] = std::isfinite(self->ground_d_) ? N_VGetArrayPointer(y)[kPos + 2] - self->ground_d_ : -1.0;
    return 0;
  }
  static void OnError(int, const char* module, const char* function, char* msg, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    self->error_ = std::string(module) + "." + function + ": " + msg;
  }
  void AccumulateCounters() {
    long nfe = 0, ns = 0;
    CVodeGetNumRhsEvals(mem_, &nfe);
    CVodeGetNumSteps(mem_, &ns);
    rhs_acc_ += nfe;
    steps_acc_ += ns;
  }
  AdvanceStatus Fail(const std::string& msg) {
    error_ = msg;
    return AdvanceStatus::kFailure;
  }
  static void Check(int flag, const char* what) {
    ISIM_CHECK(flag == 0, std::string(what) + " returned " + std::to_string(flag));
  }

  IntegratorConfig cfg_;
  PlantModel model_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;    // rigid-body state (kRigidSize) at t_
  N_Vector out_ = nullptr;  // dense output
  N_Vector atol_ = nullptr; // per-component absolute tolerances
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  void* mem_ = nullptr;
  PlantInput input_;
  double ground_d_ = std::numeric_limits<double>::infinity();
  double t_ = 0;
  double x_[kStateSize] = {};  // the full state at t_ (rotors included)
  double t_seg_ = 0;           // start of the current interval
  double rotor0_[4] = {};      // rotor states there
  bool needs_reinit_ = true;
  std::string error_;
  long long rhs_acc_ = 0, steps_acc_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> MakeCvodeIntegrator(const IntegratorConfig& c, const VehicleParams& p) {
  return std::make_unique<CvodeIntegrator>(c, p);
}

}  // namespace isim::sim
