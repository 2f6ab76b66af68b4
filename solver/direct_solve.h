#pragma once

#include "solver/linear_algebra.h"

#include <deal.II/base/mpi.h>
#include <deal.II/lac/solver_control.h>

#ifdef GRANFLOW_LA_PETSC
#include <deal.II/lac/petsc_solver.h>
#else
#include <deal.II/lac/trilinos_solver.h>
#endif

namespace granflow::solver
{
/**
 * @brief x = @p matrix^-1 @p b by the sparse direct solver of the backend (MUMPS with PETSc,
 * Amesos_Klu with Trilinos) on @p communicator; @p control records the step.
 */
inline void solve_direct(const LA::MPI::SparseMatrix &matrix,
                         LA::MPI::Vector             &x,
                         const LA::MPI::Vector       &b,
                         dealii::SolverControl       &control,
                         const MPI_Comm               communicator)
{
#ifdef GRANFLOW_LA_PETSC
  dealii::PETScWrappers::SparseDirectMUMPS direct(control, communicator);
  direct.solve(matrix, x, b);
#else
  (void)communicator;
  dealii::TrilinosWrappers::SolverDirect::AdditionalData data(false, "Amesos_Klu");
  dealii::TrilinosWrappers::SolverDirect                 direct(control, data);
  direct.solve(matrix, x, b);
#endif
}
} // namespace granflow::solver
