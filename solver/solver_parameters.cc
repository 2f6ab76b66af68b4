#include "solver/solver_parameters.h"

#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace granflow::solver
{
// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, CellGeometry &p)
{
  using namespace dealii::Patterns;
  e.enter("Geometry");
  {
    e("Inner radius",
      p.inner_radius,
      Double(),
      "Radius R_i of the static inner cylinder [m]. 0 < R_i < R_s; 0 (no inner "
      "cylinder, the disk cell of Fenistein & van Hecke) with a 'Mesh/File' "
      "whose inner boundary is the axis r = 0 (boundary id 5).");
    e("Outer radius",
      p.outer_radius,
      Double(),
      "Radius R_o of the rotating outer cylinder [m]. R_o > R_s.");
    e("Split radius",
      p.split_radius,
      Double(),
      "Radius R_s of the bottom split [m]: the bottom is static for r < R_s and "
      "rotates with the outer cylinder for r > R_s. R_i < R_s < R_o.");
    e("Filling height",
      p.filling_height,
      Double(),
      "Filling height H [m]; the flat free surface is at z = H. H > 0.");
  }
  e.leave();
}



void CellGeometry::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<CellGeometry>(prm);
}



void CellGeometry::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  validate(true);
}



void CellGeometry::validate(const bool allow_axis) const
{
  if (allow_axis ? !(inner_radius >= 0.0) : !(inner_radius > 0.0))
    throw_out_of_range(
        "Geometry/Inner radius", inner_radius, allow_axis ? "it must be >= 0" : "it must be > 0");
  if (!(outer_radius > inner_radius))
    throw_out_of_range("Geometry/Outer radius",
                       outer_radius,
                       "it must exceed 'Inner radius' = " + number_string(inner_radius));
  if (!(split_radius > inner_radius && split_radius < outer_radius))
    throw_out_of_range(
        "Geometry/Split radius",
        split_radius,
        "it must lie strictly between 'Inner radius' = " + number_string(inner_radius) +
            " and 'Outer radius' = " + number_string(outer_radius));
  if (!(filling_height > 0.0))
    throw_out_of_range("Geometry/Filling height", filling_height, "it must be > 0");
}



const std::vector<std::pair<std::string, MeshParameters::Partitioner>> &
MeshParameters::partitioner_names()
{
  static const std::vector<std::pair<std::string, Partitioner>> names{
      {"p4est", Partitioner::p4est}, {"metis", Partitioner::metis}};
  return names;
}



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, MeshParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Mesh");
  {
    e("File",
      p.file,
      dealii::Patterns::Anything(),
      "Gmsh mesh (.msh, format 2.2 or 4.1) of the half plane, points (r, z) (or "
      "(x, z) for Cell = planar), physical curve tags = the boundary ids of "
      "meshes/README.md; relative to the parameter file's folder. Empty: the "
      "generated mesh (Radial/Vertical cells and grading). 'Global refinements' "
      "and 'Split refinements' apply to either.");
    e("Partitioner",
      p.partitioner,
      MeshParameters::partitioner_names(),
      "How the mesh is distributed among the MPI ranks: 'p4est' (space-filling "
      "curve of parallel::distributed::Triangulation) or 'metis' (the serial mesh "
      "partitioned by METIS into a parallel::fullydistributed::Triangulation; "
      "no refinement after partitioning).");
    e("Radial cells",
      p.radial_cells,
      Integer(2, 10000),
      "Number of coarse cells in r, split between [R_i, R_s] and [R_s, R_o] in "
      "proportion to their lengths (at least one each).");
    e("Vertical cells", p.vertical_cells, Integer(1, 10000), "Number of coarse cells in z.");
    e("Radial grading",
      p.radial_grading,
      Double(1, 2),
      "Size ratio of neighbouring coarse cells in r, growing away from the split "
      "R_s on both sides [-]; 1 = uniform.");
    e("Vertical grading",
      p.vertical_grading,
      Double(1, 2),
      "Size ratio of neighbouring coarse cells in z, growing from the bottom "
      "upwards [-]; 1 = uniform.");
    e("Global refinements",
      p.global_refinements,
      Integer(0, 8),
      "Uniform refinements of the graded mesh.");
    e("Split refinements",
      p.split_refinements,
      Integer(0, 12),
      "Additional local refinements of the cells touching the velocity jump at "
      "the split (R_s, 0), after the global ones.");
    e("Velocity degree",
      p.velocity_degree,
      Integer(1, 4),
      "Polynomial degree k of the velocity (Q_k); full mode uses Q_k-Q_(k-1) "
      "Taylor-Hood elements and needs k >= 2.");
  }
  e.leave();
}



void MeshParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<MeshParameters>(prm);
}



void MeshParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
}



const std::vector<std::pair<std::string, AdaptiveRefinementParameters::Indicator>> &
AdaptiveRefinementParameters::indicator_names()
{
  static const std::vector<std::pair<std::string, Indicator>> names{
      {"kelly", Indicator::kelly},
      {"strain rate", Indicator::strain_rate},
      {"band", Indicator::band}};
  return names;
}



const std::vector<std::pair<std::string, AdaptiveRefinementParameters::Strategy>> &
AdaptiveRefinementParameters::strategy_names()
{
  static const std::vector<std::pair<std::string, Strategy>> names{
      {"fixed fraction", Strategy::fixed_fraction}, {"fixed number", Strategy::fixed_number}};
  return names;
}



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, AdaptiveRefinementParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Mesh");
  e.enter("Adaptive refinement");
  {
    e("Cycles",
      p.cycles,
      Integer(0, 100),
      "Adaptive refinement cycles after the first solve on the generated mesh "
      "(0 = off): estimate, refine and coarsen, solve again with Newton started "
      "from the transferred solution. Each cycle K writes "
      "solution_cycle_K.pvtu (all cycles: solution_cycles.pvd) and one row of "
      "refinement.csv; the last cycle also the usual outputs. Flow model = swirl "
      "only.");
    e("Refine fraction",
      p.refine_fraction,
      Double(0, 1),
      "Share of the cells ('Strategy = fixed number') or of the summed "
      "indicator ('fixed fraction') that is refined per cycle [-], 0..1.");
    e("Coarsen fraction",
      p.coarsen_fraction,
      Double(0, 1),
      "The same for coarsening (cells of the smallest indicator; only cells "
      "made by refinement can be coarsened) [-], 0..1; Refine fraction + "
      "Coarsen fraction <= 1.");
    e("Indicator",
      p.indicator,
      AdaptiveRefinementParameters::indicator_names(),
      "Cell-wise indicator: 'kelly' (Kelly estimator of u_theta, v_y on the "
      "planar cell; zero normal derivative on the free surface), 'strain rate' "
      "(cell diameter h_K times the rms strain rate gdot of the cell, Eq. 2.4: "
      "the velocity difference across the cell) or 'band' (max - min of the "
      "normalised velocity omega = u_theta / (2 pi r f), v_y / v on the planar "
      "cell, in the cell: the share of the 0..1 band profile the erf fit of "
      "Eq. 2.28 sees in one cell).");
    e("Strategy",
      p.strategy,
      AdaptiveRefinementParameters::strategy_names(),
      "Cell selection (parallel::distributed::GridRefinement): 'fixed number' "
      "(refine the 'Refine fraction' of the cells with the largest indicator: "
      "the cells grow by a known factor, about 1 + 3 x fraction) or 'fixed "
      "fraction' (refine the cells whose indicators sum to 'Refine fraction' of "
      "the total).");
    e("Maximum level",
      p.maximum_level,
      Integer(1, 20),
      "No cell is refined beyond this refinement level of the coarse mesh "
      "(Mesh/Global and Split refinements count), 1..20.");
  }
  e.leave();
  e.leave();
}



void AdaptiveRefinementParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<AdaptiveRefinementParameters>(prm);
}



void AdaptiveRefinementParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  if (!(refine_fraction >= 0.0 && refine_fraction <= 1.0))
    throw_out_of_range(
        "Mesh/Adaptive refinement/Refine fraction", refine_fraction, "it must lie in [0, 1]");
  if (!(coarsen_fraction >= 0.0 && coarsen_fraction <= 1.0 - refine_fraction))
    throw_out_of_range("Mesh/Adaptive refinement/Coarsen fraction",
                       coarsen_fraction,
                       "it must lie in [0, 1 - 'Refine fraction'] = [0, " +
                           number_string(1.0 - refine_fraction) + "]");
}



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, NonlinearSolverParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Nonlinear solver");
  {
    e("Tolerance",
      p.tolerance,
      Double(0),
      "Convergence criterion of the final stage: Euclidean norm of the momentum "
      "residual at the free degrees of freedom divided by that of the boundary "
      "reactions (scale free) [-]. Must be > 0.");
    e("Stage tolerance",
      p.stage_tolerance,
      Double(0),
      "The same criterion for the intermediate continuation stages [-].");
    e("Maximum iterations",
      p.max_iterations,
      Integer(1, 10000),
      "Newton steps allowed per continuation stage.");
    e("Picard iterations",
      p.picard_iterations,
      Integer(0, 1000),
      "Fixed-viscosity (Picard) steps before Newton in the first stage.");
    e("Continuation start strain rate floor",
      p.continuation_start_floor,
      Double(0),
      "Strain-rate floor gdot_0 [1/s] of the first continuation stage; the "
      "floor is then divided by 1/'Continuation factor' per stage down to "
      "'Rheology/Regularization/Strain rate floor'. A value <= the final floor "
      "disables continuation.");
    e("Continuation factor",
      p.continuation_factor,
      Double(0, 1),
      "Ratio of successive strain-rate floors, 0 < factor < 1 [-].");
    e("Line search",
      p.line_search,
      Bool(),
      "Backtracking line search on the residual norm (Armijo condition).");
    e("Minimum step length",
      p.min_step_length,
      Double(0, 1),
      "Smallest step length of the line search before the step is taken "
      "anyway [-].");
    e("Step tolerance",
      p.step_tolerance,
      Double(0),
      "Relative step criterion ||dx|| / ||x|| [-] for a residual at its "
      "round-off floor: when the line search finds no decrease along the Newton "
      "direction, the iterate is accepted as converged if the full Newton update "
      "is below this fraction of the solution and the residual ratio is below "
      "'Step tolerance residual factor' times the criterion (a "
      "'converged_step' row in convergence.csv). 0 disables it.");
    e("Step tolerance residual factor",
      p.step_residual_factor,
      Double(1),
      "How far above 'Tolerance' (or 'Stage tolerance') the residual ratio may "
      "be for the step criterion to apply [-], >= 1.");
    e("Pressure iterations",
      p.pressure_iterations,
      Integer(1, 1000),
      "Outer iterations between the flow and the lithostatic pressure when the "
      "volume fraction comes from the closure (Rheology/Volume fraction/Model = "
      "closure).");
    e("Pressure tolerance",
      p.pressure_tolerance,
      Double(0),
      "Relative change of the bottom pressure that ends the volume-fraction "
      "iteration [-].");
  }
  e.leave();
}



void NonlinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<NonlinearSolverParameters>(prm);
}



void NonlinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  if (!(tolerance > 0.0))
    throw_out_of_range("Nonlinear solver/Tolerance", tolerance, "it must be > 0");
  if (!(stage_tolerance > 0.0))
    throw_out_of_range("Nonlinear solver/Stage tolerance", stage_tolerance, "it must be > 0");
  if (!(continuation_factor > 0.0 && continuation_factor < 1.0))
    throw_out_of_range("Nonlinear solver/Continuation factor",
                       continuation_factor,
                       "it must lie strictly between 0 and 1");
  if (!(min_step_length > 0.0))
    throw_out_of_range("Nonlinear solver/Minimum step length", min_step_length, "it must be > 0");
}



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, LinearSolverParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Linear solver");
  {
    e("Type",
      p.type,
      Selection("cg-amg|fgmres-block|direct"),
      "Linear solver of each Newton step: 'cg-amg' (conjugate gradients with "
      "algebraic multigrid; swirl mode), 'fgmres-block' (FGMRES with the block "
      "preconditioner: AMG on velocity, 1/eta-weighted pressure mass matrix for "
      "the Schur complement; full mode) or 'direct' (sparse LU, small problems). "
      "The iterative choice that does not fit the mode is mapped to the one that "
      "does.");
    e("Relative tolerance",
      p.relative_tolerance,
      Double(0, 1),
      "Residual reduction of the linear solver per Newton step [-]: the lower bound of the "
      "Eisenstat-Walker-type forcing min(1e-3, residual ratio) used in each step.");
    e("Maximum iterations",
      p.max_iterations,
      Integer(1, 100000),
      "Iteration cap of the linear solver.");
  }
  e.leave();
}



void LinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<LinearSolverParameters>(prm);
}



void LinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  if (!(relative_tolerance > 0.0))
    throw_out_of_range("Linear solver/Relative tolerance", relative_tolerance, "it must be > 0");
}



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h).
template <class Entries>
static void entries(Entries &e, OutputParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Output");
  {
    e("Directory",
      p.directory,
      dealii::Patterns::Anything(),
      "Output directory of the run (created if needed).");
    e("Shear band heights",
      p.band_heights,
      Integer(30, 100000),
      "Number N of heights z = H k / N, k = 1..N, of shear_band.csv (>= 30).");
    e("Radial samples",
      p.radial_samples,
      Integer(10, 1000000),
      "Samples of omega(r) per height, uniform in [R_i, R_o], for the erf fit.");
    e("Write fields",
      p.write_fields,
      Bool(),
      "Write solution.pvtu/.vtu with all fields for ParaView.");
    e("Write HDF5", p.write_hdf5, Bool(), "Also write solution.h5 + solution.xdmf.");
    e("Quiet",
      p.quiet,
      Bool(),
      "No per-iteration output on the terminal (convergence.csv is written "
      "anyway).");
    e("Plot",
      p.plot,
      Bool(),
      "granflow solve and refine write band.png (omega in r-z with the band, "
      "R_c(z), W(z)); needs python3 with matplotlib, skipped with a notice "
      "otherwise. The environment variable GRANFLOW_PLOTS=0 also turns it off.");
  }
  e.leave();
}



void OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<OutputParameters>(prm);
}



void OutputParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  if (directory.empty())
    throw InputError("Parameter 'Output/Directory' is empty: give a directory name.");
}



void SolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  const SolverParameters d;
  prm.declare_entry("Cell",
                    "ring",
                    Selection("ring|planar"),
                    "Split-bottom cell: 'ring' (axisymmetric ring cell of subsection Geometry, "
                    "driven by Operating conditions/Rotation frequency) or 'planar' (linear cell "
                    "of thesis Ch. 6, Fig. 6.1, subsection Planar cell: out-of-plane velocity "
                    "v_y(x, z), periodic in y; swirl mode only; Mesh/Radial cells and Radial "
                    "grading then apply to x).");
  prm.declare_entry("Flow model",
                    "",
                    dealii::Patterns::Anything(),
                    "The flow model: 'swirl' (local rheology, u_theta only, u_r = u_z = 0; fast, "
                    "exact when the secondary flow is negligible), 'full' (local rheology, u_r, "
                    "u_theta, u_z, p_dyn: steady axisymmetric Navier-Stokes with inertia and "
                    "centrifugal term, Eqs. A.1-A.4) or 'nonlocal' (nonlocal granular fluidity "
                    "in swirl form, Rheology/Nonlocal and subsection Nonlocal solver). Empty: "
                    "taken from the deprecated 'Mode' and 'Rheology/Model = nonlocal' (swirl "
                    "if neither is set).");
  prm.declare_entry("Mode",
                    "swirl",
                    Selection("swirl|full"),
                    "Deprecated, use 'Flow model' (which it translates to when 'Flow model' is "
                    "empty): 'swirl' or 'full'.");
  prm.declare_entry("Rheology pressure",
                    "lithostatic",
                    Selection("lithostatic|mechanical"),
                    "Pressure p in the rheology: 'lithostatic' p(z) = g int_z^H rho_p phi dz' "
                    "(App. A) or 'mechanical' (lithostatic + dynamic pressure; full mode only).");
  prm.enter_subsection("Operating conditions");
  {
    prm.declare_entry("Rotation frequency",
                      number_string(d.rotation_frequency),
                      Double(),
                      "Rotation frequency f of the outer cylinder and outer bottom [rev/s]; "
                      "angular velocity 2 pi f. Must be > 0.");
  }
  prm.leave_subsection();
  CellGeometry::declare_parameters(prm);
  PlanarCellGeometry::declare_parameters(prm);
  MeshParameters::declare_parameters(prm);
  AdaptiveRefinementParameters::declare_parameters(prm);
  NonlinearSolverParameters::declare_parameters(prm);
  LinearSolverParameters::declare_parameters(prm);
  OutputParameters::declare_parameters(prm);
  rheology::RheologyParameters::declare_parameters(prm);
}



const std::vector<std::pair<std::string, SolverParameters::FlowModel>> &
SolverParameters::flow_model_names()
{
  static const std::vector<std::pair<std::string, FlowModel>> names{
      {"swirl", FlowModel::swirl}, {"full", FlowModel::full}, {"nonlocal", FlowModel::nonlocal}};
  return names;
}



void SolverParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  // Deprecation notes once, on rank 0.
  std::ostringstream notes;
  parse_parameters(prm, notes);
  if (!notes.str().empty() && dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cerr << notes.str();
}



void SolverParameters::parse_parameters(dealii::ParameterHandler &prm, std::ostream &notes)
{
  cell           = prm.get("Cell") == "planar" ? Cell::planar : Cell::ring;
  pressure_model = prm.get("Rheology pressure") == "mechanical" ? PressureModel::mechanical
                                                                : PressureModel::lithostatic;
  prm.enter_subsection("Operating conditions");
  rotation_frequency = prm.get_double("Rotation frequency");
  prm.leave_subsection();
  if (!(rotation_frequency > 0.0))
    throw_out_of_range(
        "Operating conditions/Rotation frequency", rotation_frequency, "it must be > 0");
  geometry.parse_parameters(prm);
  planar.parse_parameters(prm);
  mesh.parse_parameters(prm);
  adaptive_refinement.parse_parameters(prm);
  nonlinear.parse_parameters(prm);
  linear.parse_parameters(prm);
  output.parse_parameters(prm);
  rheology.parse_parameters(prm);
  // The imposed rate of the creep rate law (Rheology/Friction/Creep rate exponent): the ring's
  // Omega = 2 pi f. The planar cell has no rotation rate (the law then refuses to run).
  if (cell == Cell::ring)
    rheology.set_imposed_rotation_rate(2.0 * M_PI * rotation_frequency);

  // 'Flow model' replaces 'Mode' and the friction-law value 'Rheology/Model = nonlocal' that
  // switched the solver; files of earlier versions keep working.
  const std::string given      = prm.get("Flow model");
  const bool        old_full   = prm.get("Mode") == "full";
  const bool        old_nonloc = rheology.is_nonlocal();
  if (given.empty())
  {
    if (old_full && old_nonloc)
      throw InputError("Parameter 'Mode' = full is not available with 'Rheology/Model' = "
                       "nonlocal: the nonlocal fluidity model is swirl-only; write 'Flow model = "
                       "nonlocal' (and no 'Mode').");
    flow_model = old_nonloc ? FlowModel::nonlocal : old_full ? FlowModel::full : FlowModel::swirl;
    if (old_full || old_nonloc)
      notes << "granflow: parameter "
            << (old_nonloc ? "'Rheology/Model = nonlocal'" : "'Mode = full'")
            << " is deprecated; write 'set Flow model = "
            << enum_name(flow_model, flow_model_names()) << "' instead." << std::endl;
  }
  else
  {
    flow_model = parse_enum("Flow model", given, flow_model_names());
    if (old_full && flow_model != FlowModel::full)
      throw InputError("Parameter 'Mode' = full contradicts 'Flow model' = " + given +
                       "; remove the deprecated 'Mode'.");
    if (old_nonloc && flow_model != FlowModel::nonlocal)
      throw InputError("Parameter 'Rheology/Model' = nonlocal contradicts 'Flow model' = " + given +
                       "; use 'Flow model = nonlocal' with a local law in "
                       "'Rheology/Nonlocal/Local law'.");
    // The nonlocal model reads its local law from Rheology/Nonlocal.
    if (flow_model == FlowModel::nonlocal)
      rheology.model = "nonlocal";
  }
  mode = flow_model == FlowModel::full ? Mode::full : Mode::swirl;

  if (mode == Mode::swirl && pressure_model == PressureModel::mechanical)
    throw InputError("Parameter 'Rheology pressure' = mechanical needs 'Flow model' = full (swirl "
                     "mode has no dynamic pressure).");
  if (cell == Cell::planar && mode == Mode::full)
    throw InputError(
        "Parameter " + std::string(given.empty() ? "'Mode' = full" : "'Flow model' = full") +
        " is not available with 'Cell' = planar: the planar "
        "cell solves the out-of-plane velocity v_y(x, z) only; use 'Flow model' = swirl.");
  if (cell == Cell::ring && mesh.file.empty() && !(geometry.inner_radius > 0.0))
    throw_out_of_range("Geometry/Inner radius",
                       geometry.inner_radius,
                       "the generated mesh needs > 0; R_i = 0 (no inner cylinder) needs a "
                       "'Mesh/File' whose inner boundary is the axis r = 0 (boundary id 5)");
  if (mode == Mode::full && mesh.velocity_degree < 2)
    throw_out_of_range("Mesh/Velocity degree",
                       mesh.velocity_degree,
                       "full mode needs >= 2 (Taylor-Hood Q_k-Q_(k-1))");
}
} // namespace granflow::solver
