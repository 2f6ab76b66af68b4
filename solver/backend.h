#pragma once

namespace granflow::solver
{
/**
 * @brief The linear-algebra backend this build's solver uses (solver/linear_algebra.h): "PETSc"
 * (configured with -DGRANFLOW_USE_PETSC=ON) or "Trilinos". summary.json (`linear_algebra`), the
 * first line of a solve and `granflow --version` name it.
 */
const char *linear_algebra_name();
} // namespace granflow::solver
