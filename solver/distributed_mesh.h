#pragma once

#include "solver/solver_parameters.h"

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <memory>

namespace granflow::solver
{
/** @brief Fills an empty triangulation with the mesh of a cell (boundary ids, refinements). */
using MeshGenerator = std::function<void(dealii::Triangulation<2> &)>;



/**
 * @brief A new, empty distributed triangulation on @p communicator for 'Mesh/Partitioner':
 * p4est (parallel::distributed::Triangulation, the space-filling-curve partition) or METIS
 * (parallel::fullydistributed::Triangulation, filled from a METIS-partitioned serial mesh).
 * The solvers hold it by its base class; fill it with fill_distributed_triangulation().
 */
std::unique_ptr<dealii::parallel::DistributedTriangulationBase<2>>
make_distributed_triangulation(MPI_Comm communicator, MeshParameters::Partitioner partitioner);



/**
 * @brief Fill the (cleared) @p triangulation with the mesh of @p generator. A p4est
 * triangulation is filled by the generator directly; a fully distributed one gets the mesh the
 * generator makes on a serial triangulation (every rank builds it), partitioned by METIS into one
 * part per rank (GridTools::partition_triangulation) and described per rank
 * (TriangulationDescription::Utilities::create_description_from_triangulation). Collective.
 */
void fill_distributed_triangulation(
    dealii::parallel::DistributedTriangulationBase<2> &triangulation,
    const MeshGenerator                               &generator);



/**
 * @brief Refine @p triangulation globally once; only a p4est triangulation can (a METIS one is
 * refined through 'Mesh/Global refinements' before partitioning): throws an InputError otherwise.
 */
void refine_distributed_triangulation(
    dealii::parallel::DistributedTriangulationBase<2> &triangulation);



/** @brief The number of locally owned active cells of every rank (collective). */
std::vector<unsigned int>
cells_per_rank(const dealii::parallel::DistributedTriangulationBase<2> &triangulation);
} // namespace granflow::solver
