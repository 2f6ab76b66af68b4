#include "solver/nonlocal/nonlocal_run.h"

#include "solver/run.h"

namespace granflow::solver::nonlocal
{
using namespace dealii;

FluidityFloors fluidity_floors(const rheology::RheologyParameters &rheology,
                               const NonlocalSolverParameters     &nonlocal)
{
  FluidityFloors floors;
  floors.fluidity         = nonlocal.fluidity_floor;
  floors.friction         = nonlocal.friction_floor;
  floors.strain_rate      = nonlocal.strain_rate_floor;
  floors.minimum_friction = nonlocal.minimum_friction;
  floors.pressure         = rheology.regularization.pressure_floor;
  return floors;
}



void declare_nonlocal_solve_parameters(ParameterHandler &prm)
{
  SolverParameters::declare_parameters(prm);
  NonlocalSolverParameters::declare_parameters(prm);
}



SolveReport solve_split_bottom_nonlocal(const SolverParameters &parameters,
                                        const ParameterHandler &prm,
                                        const ParameterInput   &input,
                                        const MPI_Comm          comm)
{
  NonlocalSolverParameters nonlocal;
  nonlocal.parse_parameters(prm);
  return solve_split_bottom_nonlocal(parameters, nonlocal, prm, input, comm);
}



SolveReport solve_split_bottom_nonlocal(const SolverParameters         &parameters,
                                        const NonlocalSolverParameters &nonlocal,
                                        const ParameterHandler         &prm,
                                        const ParameterInput           &input,
                                        const MPI_Comm                  comm)
{
  return run_solve(parameters, make_nonlocal_model(parameters, nonlocal, comm), prm, input, comm);
}
} // namespace granflow::solver::nonlocal
