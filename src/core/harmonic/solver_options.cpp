// HarmonicSolver's option names and checks (harmonic/solver.hpp): toString / fromString,
// SolverOptions::validate(), SolveResult::summary().
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

const char* toString(Method m) {
  switch (m) {
    case Method::kJacobi: return "jacobi";
    case Method::kGaussSeidel: return "gauss_seidel";
    case Method::kSor: return "sor";
    case Method::kRedBlackSor: return "red_black_sor";
    case Method::kAdi: return "adi";
    case Method::kMultigrid: return "multigrid";
    case Method::kAuto: return "auto";
  }
  return "?";
}
Method methodFromString(const std::string& s) {
  if (s == "jacobi") return Method::kJacobi;
  if (s == "gauss_seidel" || s == "gs") return Method::kGaussSeidel;
  if (s == "sor") return Method::kSor;
  if (s == "red_black_sor" || s == "rbsor") return Method::kRedBlackSor;
  if (s == "adi") return Method::kAdi;
  if (s == "multigrid" || s == "mg") return Method::kMultigrid;
  if (s == "auto") return Method::kAuto;
  throw std::invalid_argument(
      "method must be jacobi, gauss_seidel, sor, red_black_sor, adi, multigrid or auto (got '" + s +
      "')");
}
const char* toString(Boundary b) { return b == Boundary::kDirichlet ? "dirichlet" : "neumann"; }
const char* toString(StopRule r) {
  switch (r) {
    case StopRule::kMaxChange: return "max_change";
    case StopRule::kResidual: return "residual";
    case StopRule::kDescent: return "descent";
    case StopRule::kCertificate: return "certificate";
  }
  return "?";
}
StopRule stopRuleFromString(const std::string& s) {
  if (s == "max_change") return StopRule::kMaxChange;
  if (s == "residual") return StopRule::kResidual;
  if (s == "descent") return StopRule::kDescent;
  if (s == "certificate") return StopRule::kCertificate;
  throw std::invalid_argument(
      "stop rule must be max_change, residual, descent or certificate (got '" + s + "')");
}
const char* toString(InitialGuess g) {
  switch (g) {
    case InitialGuess::kCold: return "cold";
    case InitialGuess::kSummedPotential: return "summed_potential";
    case InitialGuess::kDistanceTransform: return "distance_transform";
    case InitialGuess::kFastDistance: return "fast_distance";
  }
  return "?";
}
InitialGuess initialGuessFromString(const std::string& s) {
  if (s == "cold") return InitialGuess::kCold;
  if (s == "summed_potential") return InitialGuess::kSummedPotential;
  if (s == "distance_transform") return InitialGuess::kDistanceTransform;
  if (s == "fast_distance") return InitialGuess::kFastDistance;
  throw std::invalid_argument(
      "initial guess must be cold, summed_potential, distance_transform or fast_distance (got '" +
      s + "')");
}
const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kIterationBudget: return "iteration_budget";
    case SolveStatus::kTimeBudget: return "time_budget";
    case SolveStatus::kInvalidGoal: return "invalid_goal";
    case SolveStatus::kNoSink: return "no_sink";
    case SolveStatus::kDiverged: return "diverged";
  }
  return "?";
}

const char* toString(Kernel k) { return k == Kernel::kUniform ? "uniform" : "quadtree"; }
Kernel kernelFromString(const std::string& s) {
  if (s == "uniform") return Kernel::kUniform;
  if (s == "quadtree") return Kernel::kQuadtree;
  throw std::invalid_argument("kernel must be uniform or quadtree (got '" + s + "')");
}

void SolverOptions::validate() const {
  auto bad = [](const std::string& field, double v, const std::string& why) {
    std::ostringstream s;
    s << "SolverOptions." << field << " " << why << " (got " << v << ")";
    throw std::invalid_argument(s.str());
  };
  if (!(max_change_tolerance > 0.0) || !std::isfinite(max_change_tolerance))
    bad("max_change_tolerance", max_change_tolerance, "must be a finite number > 0");
  if (!(residual_tolerance > 0.0) || !std::isfinite(residual_tolerance))
    bad("residual_tolerance", residual_tolerance, "must be a finite number > 0");
  if (!(omega == 0.0 || (omega > 0.0 && omega < 2.0)))
    bad("omega", omega, "must be 0 (automatic) or in (0, 2)");
  if (check_every < 1) bad("check_every", check_every, "must be >= 1");
  if (max_iterations < 1) bad("max_iterations", max_iterations, "must be >= 1");
  if (threads < 1 || threads > 2) bad("threads", threads, "must be 1 or 2");
  if (mg_smoothing < 1) bad("mg_smoothing", mg_smoothing, "must be >= 1");
  if (mg_cycle != 1 && mg_cycle != 2)
    bad("mg_cycle", mg_cycle, "must be 1 (V-cycle) or 2 (W-cycle)");
  if (mg_krylov < 0 || mg_krylov > 50)
    bad("mg_krylov", mg_krylov, "must be in 0 .. 50 (0: plain cycles)");
  if (mg_compact && (resolvedMethod() != Method::kMultigrid || mg_krylov != 0 ||
                     kernel != Kernel::kUniform || representation != Representation::kScaled))
    bad("mg_compact", 1,
        "needs method multigrid on scaled storage, plain cycles (mg_krylov 0) and the uniform "
        "kernel");
  if (!(mg_correction > 0.0 && mg_correction <= 2.0))
    bad("mg_correction", mg_correction, "must be in (0, 2]");
  if (method == Method::kMultigrid && representation != Representation::kScaled)
    throw std::invalid_argument(
        std::string("SolverOptions.method multigrid needs representation scaled (got ") +
        toString(representation) + ")");
  if (quadtree_max_level < 0 || quadtree_max_level > 12)
    bad("quadtree_max_level", quadtree_max_level, "must be in 0 .. 12");
  if (!(quadtree_margin >= 0.0 && quadtree_margin <= 4.0))
    bad("quadtree_margin", quadtree_margin, "must be in [0, 4]");
  if (kernel == Kernel::kQuadtree) {
    const Method m = resolvedMethod();
    if (representation != Representation::kScaled)
      throw std::invalid_argument(
          std::string("SolverOptions.kernel quadtree needs representation scaled (got ") +
          toString(representation) + ")");
    if (boundary != Boundary::kDirichlet)
      throw std::invalid_argument(
          "SolverOptions.kernel quadtree needs boundary dirichlet (got neumann)");
    if (m != Method::kMultigrid && m != Method::kGaussSeidel && m != Method::kSor)
      throw std::invalid_argument(
          std::string("SolverOptions.kernel quadtree needs method multigrid, gauss_seidel or sor "
                      "(got ") +
          toString(m) + ")");
  }
  if (boundary == Boundary::kNeumann && representation == Representation::kLinearGoalLow)
    throw std::invalid_argument(
        "SolverOptions.boundary neumann needs representation log or linear (goal-low storage "
        "gives blocked cells the value 1, which a Neumann mean must leave out)");
}

std::string SolveResult::summary() const {
  std::ostringstream s;
  s << toString(status) << ": " << iterations << " iterations (" << total_iterations
    << " total), residual " << residual << ", max change " << max_change << ", " << unreached
    << " of " << unknowns << " unknowns unreached, " << no_descent
    << " without descent, omega " << omega << ", " << time_ms << " ms";
  if (leaves > 0) s << ", quadtree kernel: " << leaves << " leaves";
  return s.str();
}

}  // namespace harmonic
}  // namespace harmonic_nav
