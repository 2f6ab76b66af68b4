#pragma once

// The one switch between PETSc and Trilinos (deal.II step-55 style): everything else in solver/
// uses the LA:: aliases. Trilinos is the default; configure with -DGRANFLOW_USE_PETSC=ON for
// PETSc.
#include <deal.II/lac/generic_linear_algebra.h>

#if defined(GRANFLOW_USE_PETSC) && defined(DEAL_II_WITH_PETSC)
#define GRANFLOW_LA_PETSC 1
#else
#define GRANFLOW_LA_TRILINOS 1
#endif

namespace granflow::solver
{
#ifdef GRANFLOW_LA_PETSC
namespace LA = dealii::LinearAlgebraPETSc;
#else
namespace LA = dealii::LinearAlgebraTrilinos;
#endif
} // namespace granflow::solver
