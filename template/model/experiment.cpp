// Names of the enum-valued settings, as config files and outputs spell them.
#include "experiment.h"

namespace selfright::model {

const char* AnalysisKindName(AnalysisKind k) {
  switch (k) {
    case AnalysisKind::kSweep:
      return "sweep";
    case AnalysisKind::kBarrierMap:
      return "barrier_map";
    case AnalysisKind::kEnergyLandscape:
      return "energy_landscape";
    case AnalysisKind::kDesign:
      return "design";
    case AnalysisKind::kValidity:
      return "validity";
  }
  return "?";
}

const char* IntegratorName(Integrator i) {
  switch (i) {
    case Integrator::kAccurate:
      return "accurate";
    case Integrator::kPaperEuler:
      return "paper_euler";
  }
  return "?";
}
const char* BulletSolverName(BulletSolver s) {
  switch (s) {
    case BulletSolver::kMlcpDantzig:
      return "mlcp_dantzig";
    case BulletSolver::kMlcpCoulomb:
      return "mlcp_coulomb";
    case BulletSolver::kSequentialImpulse:
      return "sequential_impulse";
  }
  return "?";
}
const char* BulletCoordinatesName(BulletCoordinates c) {
  switch (c) {
    case BulletCoordinates::kMaximal:
      return "maximal";
    case BulletCoordinates::kReduced:
      return "reduced";
  }
  return "?";
}

}  // namespace selfright::model
