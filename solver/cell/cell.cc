#include "solver/cell/cell.h"

#include "core/parameter_helpers.h"

namespace granflow::solver
{
std::unique_ptr<Cell> make_cell(const SolverParameters &parameters)
{
  // One line per cell (the library is static: an explicit table, no self-registration).
  switch (parameters.cell)
  {
    case SolverParameters::Cell::ring:
      return make_ring_cell(parameters);
    case SolverParameters::Cell::planar:
      return make_planar_cell(parameters);
  }
  throw std::logic_error("make_cell: unknown cell");
}
} // namespace granflow::solver
