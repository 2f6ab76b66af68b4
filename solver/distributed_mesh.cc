#include "solver/distributed_mesh.h"

#include "core/input_error.h"

#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/grid/tria_iterator.h>
#include <deal.II/lac/sparsity_tools.h>

namespace granflow::solver
{
using namespace dealii;

namespace
{
// The same mesh smoothing for the p4est mesh and the serial mesh METIS partitions, so both
// kinds refine the generator's mesh into the same cells (p4est adds the 2:1 balance, which
// limit_level_difference_at_vertices reproduces on the serial mesh).
constexpr auto smoothing = Triangulation<2>::MeshSmoothing(
    Triangulation<2>::smoothing_on_refinement | Triangulation<2>::smoothing_on_coarsening);
} // namespace



std::unique_ptr<parallel::DistributedTriangulationBase<2>>
make_distributed_triangulation(const MPI_Comm                    communicator,
                               const MeshParameters::Partitioner partitioner)
{
  switch (partitioner)
  {
    case MeshParameters::Partitioner::p4est:
      return std::make_unique<parallel::distributed::Triangulation<2>>(communicator, smoothing);
    case MeshParameters::Partitioner::metis:
      return std::make_unique<parallel::fullydistributed::Triangulation<2>>(communicator);
  }
  throw std::logic_error("make_distributed_triangulation: unknown partitioner");
}



void fill_distributed_triangulation(parallel::DistributedTriangulationBase<2> &triangulation,
                                    const MeshGenerator                       &generator)
{
  triangulation.clear();
  auto *fully = dynamic_cast<parallel::fullydistributed::Triangulation<2> *>(&triangulation);
  if (fully == nullptr)
  {
    generator(triangulation);
    return;
  }
  const MPI_Comm   communicator = triangulation.get_communicator();
  Triangulation<2> serial(Triangulation<2>::MeshSmoothing(
      smoothing | Triangulation<2>::limit_level_difference_at_vertices));
  generator(serial);
  GridTools::partition_triangulation(
      Utilities::MPI::n_mpi_processes(communicator), serial, SparsityTools::Partitioner::metis);
  fully->create_triangulation(
      TriangulationDescription::Utilities::create_description_from_triangulation(serial,
                                                                                 communicator));
}



void refine_distributed_triangulation(parallel::DistributedTriangulationBase<2> &triangulation)
{
  if (dynamic_cast<parallel::fullydistributed::Triangulation<2> *>(&triangulation) != nullptr)
    throw InputError("Parameter 'Mesh/Partitioner' = metis: the partitioned mesh cannot be "
                     "refined after partitioning; raise 'Mesh/Global refinements' instead or use "
                     "'Mesh/Partitioner' = p4est.");
  triangulation.refine_global(1);
}



std::vector<unsigned int>
cells_per_rank(const parallel::DistributedTriangulationBase<2> &triangulation)
{
  unsigned int owned = 0;
  for (const auto &cell : triangulation.active_cell_iterators())
    if (cell->is_locally_owned())
      ++owned;
  return Utilities::MPI::all_gather(triangulation.get_communicator(), owned);
}
} // namespace granflow::solver
