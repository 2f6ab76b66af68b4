#pragma once

#include "solver/solver_parameters.h"

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace granflow::solver
{
/**
 * @brief What a mesh file of a cell must look like: the rectangle x_min < x < x_max,
 * 0 < z < z_max of the half plane (points (r, z) or (x, z)), the straight boundary pieces with
 * their ids, and the split vertex where 'Mesh/Split refinements' refine.
 */
struct MeshFileLayout
{
  /** @brief A declared extent: its parameter ("Geometry/Outer radius") and value [m]. */
  struct Extent
  {
    std::string entry;
    double      value;
  };
  /** @brief A boundary piece: id, name, and the line it lies on (coordinate @p normal = value,
   * the other coordinate in [from, to]). */
  struct Boundary
  {
    dealii::types::boundary_id id;
    std::string                name;
    unsigned int               normal;
    double                     value;
    double                     from, to;
  };

  std::string           x_name; ///< "r" or "x"
  Extent                x_min, x_max, z_max;
  std::vector<Boundary> boundaries; ///< every id must be present, no other
  dealii::Point<2>      split;      ///< must be a vertex
};



/**
 * @brief Fill the (empty) @p triangulation from the Gmsh file @p mesh.file (MSH 2.2 or 4.1,
 * ASCII, quadrilaterals; physical curve tags = boundary ids) and apply the global and split
 * refinements of @p mesh. Throws an InputError naming 'Mesh/File' when the file does not exist,
 * cannot be read, is 3-D or has triangles, has inverted cells, does not span the declared
 * extents of @p layout (both numbers given), lacks boundary ids of @p layout (listed), has ids it
 * does not know, puts an id where its boundary is not, or has no vertex at the split.
 */
void read_mesh_file(dealii::Triangulation<2> &triangulation,
                    const MeshParameters     &mesh,
                    const MeshFileLayout     &layout);

} // namespace granflow::solver
