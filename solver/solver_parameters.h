#pragma once

#include "rheology/rheology_parameters.h"
#include "solver/planar_cell.h"

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace granflow::solver
{
/**
 * @brief The split-bottom ring shear cell (DESIGN 3.2): annulus R_i < r < R_o filled to height H,
 * bottom split at R_s. SI units.
 */
struct CellGeometry
{
  double inner_radius   = 0.0147; ///< R_i [m], static inner cylinder
  double outer_radius   = 0.110;  ///< R_o [m], rotating outer cylinder
  double split_radius   = 0.085;  ///< R_s [m], static bottom r < R_s, rotating r > R_s
  double filling_height = 0.040;  ///< H [m], free surface at z = H

  /** @brief Declare `subsection Geometry`. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /**
   * @brief Read `subsection Geometry`; throws InputError unless 0 <= R_i < R_s < R_o, H > 0
   * (R_i = 0, a cell without inner cylinder, needs a mesh file with an axis boundary: checked
   * by SolverParameters::parse_parameters).
   */
  void parse_parameters(dealii::ParameterHandler &prm);
  /**
   * @brief The range checks: 0 < R_i < R_s < R_o, H > 0 (the generated mesh); with
   * @p allow_axis also R_i = 0 (a mesh file whose inner boundary is the axis r = 0).
   */
  void validate(bool allow_axis = false) const;
};



/**
 * @brief The mesh: generated (a tensor-product mesh graded geometrically towards the split
 * (R_s, 0) and the bottom) or read from a Gmsh file, plus global refinements and local
 * refinement of the cells at the split; and how it is partitioned among the MPI ranks.
 */
struct MeshParameters
{
  /** @brief How the mesh is distributed among the MPI ranks ('Mesh/Partitioner'). */
  enum class Partitioner
  {
    p4est, ///< parallel::distributed::Triangulation (space-filling curve)
    metis  ///< METIS graph partition of the serial mesh, parallel::fullydistributed
  };
  /** @brief The names of Partitioner in the parameter file. */
  static const std::vector<std::pair<std::string, Partitioner>> &partitioner_names();

  std::string  file; ///< Gmsh .msh of the cell; empty = generated mesh
  Partitioner  partitioner        = Partitioner::p4est;
  unsigned int radial_cells       = 48;   ///< coarse cells in r
  unsigned int vertical_cells     = 20;   ///< coarse cells in z
  double       radial_grading     = 1.08; ///< size ratio of neighbouring cells away from R_s
  double       vertical_grading   = 1.05; ///< size ratio of neighbouring cells upwards
  unsigned int global_refinements = 0;    ///< uniform refinements after generation
  unsigned int split_refinements  = 3;    ///< extra refinements of the cells touching (R_s, 0)
  unsigned int velocity_degree    = 2;    ///< Q_k velocity (Q_{k-1} pressure in full mode)

  static void declare_parameters(dealii::ParameterHandler &prm);
  void        parse_parameters(dealii::ParameterHandler &prm);
};



/**
 * @brief Adaptive mesh refinement (subsection Mesh/Adaptive refinement): solve, estimate,
 * refine and coarsen, re-solve from the transferred solution, 'Cycles' times.
 */
struct AdaptiveRefinementParameters
{
  /** @brief The cell-wise refinement indicator. */
  enum class Indicator
  {
    kelly,       ///< Kelly estimator of u_theta (v_y): jumps of the normal gradient over faces
    strain_rate, ///< h_K times the rms strain rate gdot of the cell (Eq. 2.4)
    band         ///< max - min of the normalised velocity (omega, v_y / v) in the cell
  };
  /** @brief How the indicator selects cells (parallel::distributed::GridRefinement). */
  enum class Strategy
  {
    fixed_fraction, ///< refine the cells that carry 'Refine fraction' of the indicator sum
    fixed_number    ///< refine 'Refine fraction' of the cells
  };

  unsigned int cycles           = 0;   ///< refinement cycles after the first solve (0: off)
  double       refine_fraction  = 0.3; ///< [-], see Strategy
  double       coarsen_fraction = 0.0; ///< [-], see Strategy
  Indicator    indicator        = Indicator::band;
  Strategy     strategy         = Strategy::fixed_number;
  unsigned int maximum_level    = 8; ///< no cell is refined beyond this level of the coarse mesh

  /** @brief The names of Indicator and Strategy in the parameter file. */
  static const std::vector<std::pair<std::string, Indicator>> &indicator_names();
  static const std::vector<std::pair<std::string, Strategy>>  &strategy_names();

  /** @brief Declare `subsection Mesh/Adaptive refinement`. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /** @brief Read it; InputError naming the entry for fractions outside [0, 1] or summing > 1. */
  void parse_parameters(dealii::ParameterHandler &prm);
};



/**
 * @brief Newton iteration with line search and continuation in the strain-rate floor.
 */
struct NonlinearSolverParameters
{
  double       tolerance                = 1e-9; ///< ||R_interior|| / ||R_reaction|| at the end
  double       stage_tolerance          = 1e-5; ///< same, for the intermediate stages
  unsigned int max_iterations           = 60;   ///< Newton steps per continuation stage
  unsigned int picard_iterations        = 3;    ///< fixed-viscosity steps before Newton
  double       continuation_start_floor = 1e-1; ///< first strain-rate floor [1/s]
  double       continuation_factor      = 0.1;  ///< floor ratio of successive stages
  bool         line_search              = true;
  double       min_step_length          = 1e-3;
  double       step_tolerance           = 1e-10; ///< ||dx|| / ||x|| at the round-off floor
  double       step_residual_factor     = 10.0;  ///< ... if ratio < factor x tolerance
  unsigned int pressure_iterations      = 20;    ///< volume-fraction closure iterations
  double       pressure_tolerance       = 1e-6;

  static void declare_parameters(dealii::ParameterHandler &prm);
  void        parse_parameters(dealii::ParameterHandler &prm);
};



/**
 * @brief Linear solver for each Newton step.
 */
struct LinearSolverParameters
{
  std::string  type = "cg-amg"; ///< "cg-amg" (swirl) / "fgmres-block" (full) / "direct"
  double       relative_tolerance = 1e-8;
  unsigned int max_iterations     = 2000;

  static void declare_parameters(dealii::ParameterHandler &prm);
  void        parse_parameters(dealii::ParameterHandler &prm);
};



/**
 * @brief What `granflow solve` writes and where.
 */
struct OutputParameters
{
  std::string  directory      = "output/split_bottom";
  unsigned int band_heights   = 40;  ///< heights of shear_band.csv (z = H k / N, k = 1..N)
  unsigned int radial_samples = 400; ///< omega(r) samples per height for the erf fit
  bool         write_fields   = true;
  bool         write_hdf5     = true;
  bool         quiet          = false; ///< no per-iteration terminal output
  bool         plot           = true;  ///< band.png (needs python3 + matplotlib)

  static void declare_parameters(dealii::ParameterHandler &prm);
  void        parse_parameters(dealii::ParameterHandler &prm);
};



/**
 * @brief Everything `granflow solve` reads: mode, cell, operating point, mesh, solvers, output
 * and the rheology block.
 */
struct SolverParameters
{
  /** @brief Which split-bottom cell is solved. */
  enum class Cell
  {
    ring,  ///< axisymmetric ring cell (subsection Geometry), u_theta(r, z)
    planar ///< linear cell of Ch. 6 (subsection Planar cell), v_y(x, z), periodic y
  };

  /** @brief Which flow model is solved ('Flow model'). */
  enum class FlowModel
  {
    swirl,   ///< local rheology, u_theta only (u_r = u_z = 0)
    full,    ///< local rheology, (u_r, u_theta, u_z, p_dyn), Eqs. A.1-A.4
    nonlocal ///< nonlocal granular fluidity, swirl form (u_theta, g)
  };

  /** @brief The names of FlowModel in the parameter file. */
  static const std::vector<std::pair<std::string, FlowModel>> &flow_model_names();

  /** @brief Which unknowns are solved for (full for FlowModel::full, swirl otherwise). */
  enum class Mode
  {
    swirl, ///< u_theta only (u_r = u_z = 0)
    full   ///< (u_r, u_theta, u_z, p_dyn), Eqs. A.1-A.4
  };
  /** @brief Which pressure the rheology sees. */
  enum class PressureModel
  {
    lithostatic, ///< p(z) = g int_z^H rho_p phi dz'
    mechanical   ///< lithostatic + p_dyn (full mode only)
  };

  Cell                         cell               = Cell::ring;
  FlowModel                    flow_model         = FlowModel::swirl;
  Mode                         mode               = Mode::swirl;
  PressureModel                pressure_model     = PressureModel::lithostatic;
  double                       rotation_frequency = 0.01; ///< f [rev/s]
  CellGeometry                 geometry;
  PlanarCellGeometry           planar;
  MeshParameters               mesh;
  AdaptiveRefinementParameters adaptive_refinement;
  NonlinearSolverParameters    nonlinear;
  LinearSolverParameters       linear;
  OutputParameters             output;
  rheology::RheologyParameters rheology;

  /** @brief Declare every entry `granflow solve` knows. */
  static void declare_parameters(dealii::ParameterHandler &prm);
  /**
   * @brief Read all entries; cross-checks throw granflow::InputError. Parameter files of
   * earlier versions (the flow model given by 'Mode' and 'Rheology/Model = nonlocal') are
   * translated with a deprecation note on @p notes.
   */
  void parse_parameters(dealii::ParameterHandler &prm);
  void parse_parameters(dealii::ParameterHandler &prm, std::ostream &notes);
};
} // namespace granflow::solver
