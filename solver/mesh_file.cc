// Gmsh meshes of the cells (meshes/README.md): read with deal.II's GridIn, checked against the
// cell's declared geometry, then refined like the generated meshes.
#include "solver/mesh_file.h"

#include "solver/split_bottom_mesh.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief "Parameter 'Mesh/File' = 'name': " (the start of every message). */
std::string prefix(const std::string &file)
{
  return "Parameter 'Mesh/File' = '" + file + "': ";
}



/** @brief What the element section of a .msh file holds: its version and element types. */
struct MshContents
{
  std::string   version;
  std::set<int> element_types;
};



/**
 * @brief Read the format line and the element types of the ASCII Gmsh file @p file (MSH 2.x:
 * one element per line; MSH 4.x: blocks "entityDim entityTag elementType n").
 */
MshContents scan_msh(const std::string &file)
{
  std::ifstream in(file);
  MshContents   contents;
  std::string   line;
  bool          format = false;
  while (std::getline(in, line))
  {
    if (line.rfind("$MeshFormat", 0) == 0)
    {
      std::getline(in, line);
      std::istringstream s(line);
      int                file_type = -1;
      s >> contents.version >> file_type;
      if (file_type != 0)
        throw InputError(prefix(file) + "a binary Gmsh file; save it as ASCII (gmsh -format "
                                        "msh22, or Mesh.Binary = 0).");
      if (contents.version.rfind("2.", 0) != 0 && contents.version.rfind("4.", 0) != 0)
        throw InputError(prefix(file) + "Gmsh format version " + contents.version +
                         " is not supported; write MSH 2.2 or 4.1 (gmsh -format msh22).");
      format = true;
    }
    else if (line.rfind("$Elements", 0) == 0 && format)
    {
      std::getline(in, line);
      std::istringstream head(line);
      std::size_t        n_blocks = 0;
      head >> n_blocks;
      const bool v2 = contents.version.rfind("2.", 0) == 0;
      for (std::size_t b = 0; b < n_blocks && std::getline(in, line); ++b)
      {
        std::istringstream s(line);
        if (v2)
        {
          int id = 0, type = 0;
          s >> id >> type;
          contents.element_types.insert(type);
        }
        else
        {
          int         entity_dim = 0, entity = 0, type = 0;
          std::size_t n = 0;
          s >> entity_dim >> entity >> type >> n;
          contents.element_types.insert(type);
          for (std::size_t k = 0; k < n && std::getline(in, line); ++k)
          {
          }
        }
      }
    }
  }
  if (!format)
    throw InputError(prefix(file) + "not a Gmsh mesh (no $MeshFormat section).");
  return contents;
}



/** @brief Check the element types: quadrilaterals (type 3) in 2-D, no 3-D or curved cells. */
void check_element_types(const std::string &file, const std::set<int> &types)
{
  // Gmsh element types (gmsh.info, "MSH file format"): 3-D, triangles, higher-order 2-D.
  static const std::set<int> volumes{4, 5, 6, 7, 11, 12, 13, 14, 17, 18, 19, 29, 30, 31, 92, 93};
  static const std::set<int> triangles{2, 9, 20, 21, 22, 23, 24, 25};
  static const std::set<int> curved_quads{10, 16, 36, 37, 38, 47};
  for (const int t : types)
  {
    if (volumes.count(t) > 0)
      throw InputError(prefix(file) + "a 3-D mesh (element type " + std::to_string(t) +
                       "); granflow needs the 2-D half plane: quadrilaterals in the plane of the "
                       "points (r, z, 0), mesh it with 'gmsh -2'.");
    if (triangles.count(t) > 0)
      throw InputError(prefix(file) + "has triangles (element type " + std::to_string(t) +
                       "); granflow needs quadrilaterals: add 'Recombine Surface{...};' (or "
                       "Mesh.RecombineAll = 1) to the .geo file.");
    if (curved_quads.count(t) > 0)
      throw InputError(prefix(file) + "has higher-order quadrilaterals (element type " +
                       std::to_string(t) +
                       "); write first-order elements (Mesh.ElementOrder = 1).");
  }
  if (types.count(3) == 0)
    throw InputError(prefix(file) + "has no quadrilaterals (no 2-D cells); mesh it with 'gmsh -2' "
                                    "and give the surface a physical tag ('Physical Surface').");
}



/** @brief Whether the bilinear map of @p cell preserves orientation at all four corners. */
bool positively_oriented(const Triangulation<2>::cell_iterator &cell)
{
  // Vertices in deal.II's lexicographic order 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1); at a corner
  // the Jacobian columns are the edges d/dxi, d/deta through it.
  const auto cross = [](const Tensor<1, 2> &a, const Tensor<1, 2> &b)
  { return a[0] * b[1] - a[1] * b[0]; };
  const Point<2> v0 = cell->vertex(0), v1 = cell->vertex(1), v2 = cell->vertex(2),
                 v3 = cell->vertex(3);
  return cross(v1 - v0, v2 - v0) > 0.0 && cross(v1 - v0, v3 - v1) > 0.0 &&
         cross(v3 - v2, v2 - v0) > 0.0 && cross(v3 - v2, v3 - v1) > 0.0;
}



std::string point_text(const std::string &x_name, const Point<2> &p)
{
  std::ostringstream s;
  s << "(" << x_name << ", z) = (" << p[0] << ", " << p[1] << ") m";
  return s.str();
}
} // namespace



void read_mesh_file(Triangulation<2>     &triangulation,
                    const MeshParameters &mesh,
                    const MeshFileLayout &layout)
{
  const std::string &file = mesh.file;
  if (!std::filesystem::is_regular_file(file))
    throw InputError(prefix(file) + "no such file (a relative path is relative to the parameter "
                                    "file's folder; on the command line, to the working "
                                    "directory).");
  check_element_types(file, scan_msh(file).element_types);

  {
    GridIn<2> grid_in;
    grid_in.attach_triangulation(triangulation);
    std::ifstream in(file);
    try
    {
      grid_in.read_msh(in);
    }
    catch (const ExceptionBase &e)
    {
      triangulation.clear();
      // deal.II refuses cells it cannot orient (inverted or twisted quadrilaterals) here too.
      throw InputError(prefix(file) +
                       "deal.II's GridIn could not read it (inverted or twisted "
                       "cells, or a malformed file):\n" +
                       std::string(e.get_exc_name()) + ": " + e.what());
    }
  }

  // Inverted cells: the bilinear map must preserve orientation at every corner.
  for (const auto &cell : triangulation.active_cell_iterators())
    if (!positively_oriented(cell))
      throw InputError(prefix(file) + "cell " + std::to_string(cell->index()) + " with centre " +
                       point_text(layout.x_name, cell->center()) +
                       " is inverted or not convex; fix the mesh in Gmsh.");

  // The mesh must span exactly the declared extents.
  Point<2> lo(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  Point<2> hi = -lo;
  for (const auto &v : triangulation.get_vertices())
    for (unsigned int d = 0; d < 2; ++d)
    {
      lo[d] = std::min(lo[d], v[d]);
      hi[d] = std::max(hi[d], v[d]);
    }
  const double scale = std::max(
      {std::abs(layout.x_min.value), std::abs(layout.x_max.value), std::abs(layout.z_max.value)});
  const double tol = 1e-9 * scale;
  const auto   check =
      [&](const double got, const MeshFileLayout::Extent &want, const std::string &what)
  {
    if (std::abs(got - want.value) > 1e-6 * scale)
    {
      std::ostringstream s;
      s.precision(10);
      s << prefix(file) << "the mesh's " << what << " is " << got << " m, but '" << want.entry
        << "' = " << want.value << " m; the mesh must span the declared geometry (change the "
        << ".geo file or the parameter).";
      throw InputError(s.str());
    }
  };
  check(lo[0], layout.x_min, "smallest " + layout.x_name);
  check(hi[0], layout.x_max, "largest " + layout.x_name);
  check(lo[1], {"the bottom z = 0", 0.0}, "lowest z");
  check(hi[1], layout.z_max, "highest z");

  // Boundary ids: every one of the layout (missing ones listed first), no other, each where its
  // boundary is.
  std::set<types::boundary_id> found;
  for (const auto &face : triangulation.active_face_iterators())
    if (face->at_boundary())
      found.insert(face->boundary_id());
  std::string missing, ids;
  for (const auto &b : layout.boundaries)
  {
    ids += (ids.empty() ? "" : ", ") + std::to_string(b.id) + " (" + b.name + ")";
    if (found.count(b.id) == 0)
      missing += (missing.empty() ? "" : ", ") + std::to_string(b.id) + " (" + b.name + ")";
  }
  if (!missing.empty())
    throw InputError(prefix(file) + "boundary ids missing: " + missing +
                     "; tag these curves with 'Physical Curve(id) = {...};' (meshes/README.md; "
                     "untagged boundary curves get id 0).");
  std::map<types::boundary_id, const MeshFileLayout::Boundary *> known;
  for (const auto &b : layout.boundaries)
    known[b.id] = &b;
  for (const auto &face : triangulation.active_face_iterators())
    if (face->at_boundary())
    {
      const types::boundary_id id = face->boundary_id();
      const auto               it = known.find(id);
      if (it == known.end())
        throw InputError(prefix(file) + "the boundary face at " +
                         point_text(layout.x_name, face->center()) + " has id " +
                         std::to_string(id) + ", which this cell does not know (ids: " + ids +
                         "; see meshes/README.md; untagged boundary curves get id 0).");
      const auto &b = *it->second;
      for (unsigned int v = 0; v < 2; ++v)
      {
        const Point<2> p     = face->vertex(v);
        const double   along = p[1 - b.normal];
        if (std::abs(p[b.normal] - b.value) > tol || along < b.from - tol || along > b.to + tol)
          throw InputError(prefix(file) + "the boundary face at " +
                           point_text(layout.x_name, face->center()) + " has id " +
                           std::to_string(id) + " (" + b.name +
                           ") but does not lie on that boundary; check the physical curve tags "
                           "(untagged boundary curves get id 0).");
      }
    }

  // The split must be a vertex (the bottom velocity jumps there).
  const auto &vertices = triangulation.get_vertices();
  if (std::none_of(vertices.begin(),
                   vertices.end(),
                   [&](const Point<2> &v) { return v.distance(layout.split) < tol; }))
    throw InputError(prefix(file) + "the split " + point_text(layout.x_name, layout.split) +
                     " is not a vertex of the mesh; put a point there in the .geo file.");

  if (mesh.global_refinements > 0)
    triangulation.refine_global(mesh.global_refinements);
  for (unsigned int k = 0; k < mesh.split_refinements; ++k)
    refine_at_vertex(triangulation, layout.split, tol);
}
} // namespace granflow::solver
