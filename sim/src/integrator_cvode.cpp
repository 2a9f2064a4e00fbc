// SUNDIALS CVODE around the plant dynamics: RAII ownership of the context, vector, matrix and
// solvers; zero-order hold on rotor commands with CVodeSetStopTime at every control tick
// (and CVodeReInit there when configured); ground contact found by CVODE's root finder.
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
  CvodeIntegrator(const IntegratorConfig& c, const VehicleParams& p) : cfg_(c), params_(p) {
    Check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(kStateSize, ctx_);
    ISIM_CHECK(y_ != nullptr, "N_VNew_Serial failed");
    N_VConst(0.0, y_);
    const bool adams = cfg_.cvode_method == "adams";
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
    ISIM_CHECK(mem_ != nullptr, "CVodeCreate failed");
    Check(CVodeInit(mem_, &CvodeIntegrator::Rhs, 0.0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(mem_, &CvodeIntegrator::OnError, this), "CVodeSetErrHandlerFn");
    Check(CVodeSStolerances(mem_, cfg_.rtol, cfg_.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(mem_, cfg_.max_num_steps), "CVodeSetMaxNumSteps");
    if (cfg_.max_step_s > 0) Check(CVodeSetMaxStep(mem_, cfg_.max_step_s), "CVodeSetMaxStep");
    if (adams) {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      ISIM_CHECK(nls_ != nullptr, "SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    } else {
      A_ = SUNDenseMatrix(kStateSize, kStateSize, ctx_);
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
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reset(double t, const double* x) override {
    std::memcpy(N_VGetArrayPointer(y_), x, sizeof(double) * kStateSize);
    t_ = t;
    needs_reinit_ = true;
  }

  AdvanceStatus Advance(double t_to, const PlantInput& in, double ground_d) override {
    if (t_to <= t_) return AdvanceStatus::kOk;
    input_ = in;
    ground_d_ = ground_d;
    if (needs_reinit_ || cfg_.reinit_at_ticks) {
      AccumulateCounters();
      if (CVodeReInit(mem_, t_, y_) != CV_SUCCESS) return Fail("CVodeReInit failed");
      // Start from the last accepted step size instead of CVODE's initial-step estimate,
      // which costs several RHS evaluations and norms at every tick.
      if (!needs_reinit_ && last_h_ > 0) CVodeSetInitStep(mem_, std::min(last_h_, t_to - t_));
      else CVodeSetInitStep(mem_, 0.0);
      needs_reinit_ = false;
    }
    if (CVodeSetStopTime(mem_, t_to) != CV_SUCCESS) return Fail("CVodeSetStopTime failed");
    error_.clear();
    double t_ret = t_;
    const int flag = CVode(mem_, t_to, y_, &t_ret, CV_NORMAL);
    if (flag < 0) {
      std::string msg = std::string("CVODE ") + CVodeGetReturnFlagName(flag) + " at t=" +
                        std::to_string(t_ret);
      if (!error_.empty()) msg += ": " + error_;
      return Fail(msg);
    }
    t_ = t_ret;
    CVodeGetLastStep(mem_, &last_h_);
    if (!std::isfinite(N_VGetArrayPointer(y_)[kPos + 2])) return Fail("non-finite state");
    if (flag == CV_ROOT_RETURN) {
      needs_reinit_ = true;  // the runner changes the state at contact
      return AdvanceStatus::kGroundContact;
    }
    t_ = t_to;
    return AdvanceStatus::kOk;
  }

  double time() const override { return t_; }
  const double* state() const override { return N_VGetArrayPointer(y_); }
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
  static int Rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    Dynamics(self->params_, N_VGetArrayPointer(y), self->input_, N_VGetArrayPointer(ydot));
    for (int i = 0; i < kStateSize; ++i)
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
  VehicleParams params_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  void* mem_ = nullptr;
  PlantInput input_;
  double ground_d_ = std::numeric_limits<double>::infinity();
  double t_ = 0;
  bool needs_reinit_ = true;
  double last_h_ = 0.0;  // last accepted internal step (s)
  std::string error_;
  long long rhs_acc_ = 0, steps_acc_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> MakeCvodeIntegrator(const IntegratorConfig& c, const VehicleParams& p) {
  return std::make_unique<CvodeIntegrator>(c, p);
}

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorConfig& c, const VehicleParams& p) {
  if (c.type == "cvode") return MakeCvodeIntegrator(c, p);
  if (c.type == "rk4") return MakeRk4Integrator(c, p);
  throw InputError("integrator.type: unknown integrator '" + c.type + "' (cvode, rk4)");
}

}  // namespace isim::sim
