#include "quell/plant/integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <Eigen/LU>

#include <limits>
#include <stdexcept>
#include <string>

namespace quell::plant {

namespace {
void check_flag(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE ") + call + " failed: " + CVodeGetReturnFlagName(flag));
}

// CVODE's Newton matrix I − γJ is 12×12. SUNDIALS' dense matrix and solver handle it with
// generic column loops, a large share of a tick (docs/performance.md). This matrix (an Eigen fixed-size 12×12) and
// solver (Eigen's LU with partial pivoting, the algorithm of denseGETRF) plug into CVODE's matrix-based interface, so
// CVODE decides exactly as before when to evaluate J, form I − γJ and factor it (and scales by the γ ratio between
// setups); only the kernels differ. (A matrix-embedded solver would bypass that logic: CVODE 6.4 then skips its setup
// calls and keeps a stale convergence rate, which lets Newton stop early.)
using Matrix12 = Eigen::Matrix<double, 12, 12>;

Matrix12& matrix_of(SUNMatrix m) { return *static_cast<Matrix12*>(m->content); }

void destroy_matrix12(SUNMatrix m) {
  if (m == nullptr) return;
  delete static_cast<Matrix12*>(m->content);
  m->content = nullptr;
  SUNMatFreeEmpty(m);
}

SUNMatrix new_matrix12(SUNContext context) {
  SUNMatrix m = SUNMatNewEmpty(context);
  if (m == nullptr) return nullptr;
  m->content = new (std::nothrow) Matrix12(Matrix12::Zero());
  if (m->content == nullptr) {
    SUNMatFreeEmpty(m);
    return nullptr;
  }
  m->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
  m->ops->clone = [](SUNMatrix a) { return new_matrix12(a->sunctx); };
  m->ops->destroy = &destroy_matrix12;
  m->ops->zero = [](SUNMatrix a) {
    matrix_of(a).setZero();
    return 0;
  };
  m->ops->copy = [](SUNMatrix from, SUNMatrix to) {
    matrix_of(to) = matrix_of(from);
    return 0;
  };
  m->ops->scaleaddi = [](sunrealtype c, SUNMatrix a) {  // A = cA + I
    Matrix12& x = matrix_of(a);
    x *= c;
    x.diagonal().array() += 1.0;
    return 0;
  };
  return m;
}

using Lu12 = Eigen::PartialPivLU<Matrix12>;

SUNLinearSolver new_lu12(SUNContext context) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (s == nullptr) return nullptr;
  s->content = new (std::nothrow) Lu12();
  if (s->content == nullptr) {
    SUNLinSolFreeEmpty(s);
    return nullptr;
  }
  s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  s->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  s->ops->setup = [](SUNLinearSolver self, SUNMatrix a) {
    Lu12& lu = *static_cast<Lu12*>(self->content);
    lu.compute(matrix_of(a));
    // Singular (a zero pivot, as denseGETRF reports): recoverable, CVODE retries smaller.
    return lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 0 ? 0 : 1;
  };
  s->ops->solve = [](SUNLinearSolver self, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    const Lu12& lu = *static_cast<const Lu12*>(self->content);
    Eigen::Map<Eigen::Matrix<double, 12, 1>>(N_VGetArrayPointer(x)) =
        lu.solve(Eigen::Map<const Eigen::Matrix<double, 12, 1>>(N_VGetArrayPointer(b)));
    return 0;
  };
  s->ops->free = [](SUNLinearSolver self) {
    if (self == nullptr) return 0;
    delete static_cast<Lu12*>(self->content);
    self->content = nullptr;
    SUNLinSolFreeEmpty(self);
    return 0;
  };
  return s;
}
}  // namespace

// CVODE's objects, owned together. The right-hand side reads the model and the held torque.
struct Integrator::Cvode {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
  const RobotModel* model = nullptr;
  Vector3 tau = Vector3::Zero();

  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (jacobian != nullptr) SUNMatDestroy(jacobian);
    if (abstol != nullptr) N_VDestroy(abstol);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    const auto* self = static_cast<const Cvode*>(user);
    const Eigen::Map<const State> x(N_VGetArrayPointer(y));
    State dx;
    self->model->derivative(x, self->tau, dx);
    Eigen::Map<State>(N_VGetArrayPointer(ydot)) = dx;
    return dx.allFinite() ? 0 : 1;  // a recoverable error: CVODE retries with a smaller step
  }

  // The analytic Jacobian, into the 12×12 matrix above.
  static int jac(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector, N_Vector,
                 N_Vector) {
    const auto* self = static_cast<const Cvode*>(user);
    const Eigen::Map<const State> x(N_VGetArrayPointer(y));
    Matrix12& jacobian = matrix_of(J);
    self->model->jacobian(x, self->tau, jacobian);
    return jacobian.allFinite() ? 0 : 1;
  }
};

Integrator::Integrator(const RobotModel& model, const State& initial, Tolerances tol)
    : model_(model), cvode_(std::make_unique<Cvode>()), x_(initial) {
  auto& c = *cvode_;
  c.model = &model_;
  check_flag(SUNContext_Create(nullptr, &c.context), "SUNContext_Create");
  c.y = N_VNew_Serial(12, c.context);
  c.abstol = N_VNew_Serial(12, c.context);
  if (c.y == nullptr || c.abstol == nullptr) throw std::bad_alloc();
  Eigen::Map<State>(N_VGetArrayPointer(c.y)) = x_;
  double* a = N_VGetArrayPointer(c.abstol);
  for (int i = 0; i < 3; ++i) {
    a[i] = tol.motor_angle_rad;
    a[3 + i] = tol.link_angle_rad;
    a[6 + i] = tol.motor_rate_rad_s;
    a[9 + i] = tol.link_rate_rad_s;
  }
  c.mem = CVodeCreate(CV_BDF, c.context);
  if (c.mem == nullptr) throw std::runtime_error("CVodeCreate failed");
  check_flag(CVodeInit(c.mem, Cvode::rhs, 0.0, c.y), "CVodeInit");
  check_flag(CVodeSetUserData(c.mem, &c), "CVodeSetUserData");
  check_flag(CVodeSVtolerances(c.mem, tol.relative, c.abstol), "CVodeSVtolerances");
  c.jacobian = new_matrix12(c.context);
  c.solver = new_lu12(c.context);
  if (c.jacobian == nullptr || c.solver == nullptr) throw std::bad_alloc();
  check_flag(CVodeSetLinearSolver(c.mem, c.solver, c.jacobian), "CVodeSetLinearSolver");
  check_flag(CVodeSetJacFn(c.mem, Cvode::jac), "CVodeSetJacFn");
  check_flag(CVodeSetMaxNumSteps(c.mem, 100000), "CVodeSetMaxNumSteps");
}

Integrator::~Integrator() = default;

void Integrator::advance(const Vector3& tau, double dt) {
  if (!(dt > 0)) throw std::invalid_argument("Integrator::advance: dt must be positive");
  if (!tau.allFinite()) throw std::invalid_argument("Integrator::advance: torque not finite");
  auto& c = *cvode_;
  if (tau != tau_) {
    // The torque jumps here: restart the multistep history from the current state.
    if (!std::isnan(tau_[0])) {
      before_reinit_ = stats();
      check_flag(CVodeReInit(c.mem, t_, c.y), "CVodeReInit");
      ++reinitialisations_;
    }
    tau_ = tau;
    c.tau = tau;
  }
  const double t_stop = t_ + dt;
  check_flag(CVodeSetStopTime(c.mem, t_stop), "CVodeSetStopTime");
  double t_reached = t_;
  check_flag(CVode(c.mem, t_stop, c.y, &t_reached, CV_NORMAL), "CVode");
  t_ = t_stop;  // CV_TSTOP_RETURN: reached exactly
  x_ = Eigen::Map<const State>(N_VGetArrayPointer(c.y));
}

State Integrator::derivative() const {
  State dx;
  model_.derivative(x_, cvode_->tau, dx);
  return dx;
}

IntegratorStats Integrator::stats() const {
  long steps = 0, rhs = 0, rhs_jacobian = 0, jacobians = 0;
  CVodeGetNumSteps(cvode_->mem, &steps);
  CVodeGetNumRhsEvals(cvode_->mem, &rhs);
  CVodeGetNumLinRhsEvals(cvode_->mem, &rhs_jacobian);
  CVodeGetNumJacEvals(cvode_->mem, &jacobians);
  IntegratorStats s = before_reinit_;
  s.steps += steps;
  s.rhs_evaluations += rhs + rhs_jacobian;
  s.jacobian_evaluations += jacobians;
  s.reinitialisations = reinitialisations_;
  return s;
}

}  // namespace quell::plant
