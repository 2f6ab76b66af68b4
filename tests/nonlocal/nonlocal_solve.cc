// Driver of the nonlocal split-bottom solve until `granflow solve` dispatches on
// Rheology/Model = nonlocal (local models go to the local solver):  nonlocal_solve FILE.prm [--set
// "Section/Name=value"]...
#include "solver/nonlocal/nonlocal_run.h"

#include "core/input_error.h"
#include "core/parameter_input.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <iostream>
#include <string>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  granflow::ParameterInput                 input;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc)
      input.overrides.push_back(argv[++i]);
    else
      input.parameter_file = a;
  }
  try
  {
    dealii::ParameterHandler prm;
    granflow::solver::nonlocal::declare_nonlocal_solve_parameters(prm);
    granflow::read_parameters(prm, input);
    granflow::solver::SolverParameters parameters;
    parameters.parse_parameters(prm);
    // The local models run the local solver, so that one driver serves both sides of a
    // comparison.
    if (parameters.rheology.is_nonlocal())
      granflow::solver::nonlocal::solve_split_bottom_nonlocal(
          parameters, prm, input, MPI_COMM_WORLD);
    else
      granflow::solver::solve_split_bottom(parameters, prm, input, MPI_COMM_WORLD);
  }
  catch (const granflow::InputError &e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
  catch (const granflow::ComputationError &e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return 3;
  }
  return 0;
}
