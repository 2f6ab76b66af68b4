#include "solver/solver_parameters.h"

#include "core/input_error.h"
#include "core/parameter_helpers.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace granflow::solver
{
namespace
{
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;
} // namespace



void CellGeometry::declare_parameters(dealii::ParameterHandler &prm)
{
  const CellGeometry d;
  prm.enter_subsection("Geometry");
  {
    prm.declare_entry("Inner radius",
                      number_string(d.inner_radius),
                      Double(),
                      "Radius R_i of the static inner cylinder [m]. 0 < R_i < R_s; 0 (no inner "
                      "cylinder, the disk cell of Fenistein & van Hecke) with a 'Mesh/File' "
                      "whose inner boundary is the axis r = 0 (boundary id 5).");
    prm.declare_entry("Outer radius",
                      number_string(d.outer_radius),
                      Double(),
                      "Radius R_o of the rotating outer cylinder [m]. R_o > R_s.");
    prm.declare_entry("Split radius",
                      number_string(d.split_radius),
                      Double(),
                      "Radius R_s of the bottom split [m]: the bottom is static for r < R_s and "
                      "rotates with the outer cylinder for r > R_s. R_i < R_s < R_o.");
    prm.declare_entry("Filling height",
                      number_string(d.filling_height),
                      Double(),
                      "Filling height H [m]; the flat free surface is at z = H. H > 0.");
  }
  prm.leave_subsection();
}



void CellGeometry::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Geometry");
  {
    inner_radius   = prm.get_double("Inner radius");
    outer_radius   = prm.get_double("Outer radius");
    split_radius   = prm.get_double("Split radius");
    filling_height = prm.get_double("Filling height");
  }
  prm.leave_subsection();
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



void MeshParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const MeshParameters d;
  prm.enter_subsection("Mesh");
  {
    prm.declare_entry("File",
                      d.file,
                      dealii::Patterns::Anything(),
                      "Gmsh mesh (.msh, format 2.2 or 4.1) of the half plane, points (r, z) (or "
                      "(x, z) for Cell = planar), physical curve tags = the boundary ids of "
                      "meshes/README.md; relative to the parameter file's folder. Empty: the "
                      "generated mesh (Radial/Vertical cells and grading). 'Global refinements' "
                      "and 'Split refinements' apply to either.");
    prm.declare_entry("Partitioner",
                      enum_name(d.partitioner, partitioner_names()),
                      Selection(selection_of(partitioner_names())),
                      "How the mesh is distributed among the MPI ranks: 'p4est' (space-filling "
                      "curve of parallel::distributed::Triangulation) or 'metis' (the serial mesh "
                      "partitioned by METIS into a parallel::fullydistributed::Triangulation; "
                      "no refinement after partitioning).");
    prm.declare_entry("Radial cells",
                      number_string(d.radial_cells),
                      Integer(2, 10000),
                      "Number of coarse cells in r, split between [R_i, R_s] and [R_s, R_o] in "
                      "proportion to their lengths (at least one each).");
    prm.declare_entry("Vertical cells",
                      number_string(d.vertical_cells),
                      Integer(1, 10000),
                      "Number of coarse cells in z.");
    prm.declare_entry("Radial grading",
                      number_string(d.radial_grading),
                      Double(1, 2),
                      "Size ratio of neighbouring coarse cells in r, growing away from the split "
                      "R_s on both sides [-]; 1 = uniform.");
    prm.declare_entry("Vertical grading",
                      number_string(d.vertical_grading),
                      Double(1, 2),
                      "Size ratio of neighbouring coarse cells in z, growing from the bottom "
                      "upwards [-]; 1 = uniform.");
    prm.declare_entry("Global refinements",
                      number_string(d.global_refinements),
                      Integer(0, 8),
                      "Uniform refinements of the graded mesh.");
    prm.declare_entry("Split refinements",
                      number_string(d.split_refinements),
                      Integer(0, 12),
                      "Additional local refinements of the cells touching the velocity jump at "
                      "the split (R_s, 0), after the global ones.");
    prm.declare_entry("Velocity degree",
                      number_string(d.velocity_degree),
                      Integer(1, 4),
                      "Polynomial degree k of the velocity (Q_k); full mode uses Q_k-Q_(k-1) "
                      "Taylor-Hood elements and needs k >= 2.");
  }
  prm.leave_subsection();
}



void MeshParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Mesh");
  {
    file             = prm.get("File");
    partitioner      = parse_enum("Mesh/Partitioner", prm.get("Partitioner"), partitioner_names());
    radial_cells     = prm.get_integer("Radial cells");
    vertical_cells   = prm.get_integer("Vertical cells");
    radial_grading   = prm.get_double("Radial grading");
    vertical_grading = prm.get_double("Vertical grading");
    global_refinements = prm.get_integer("Global refinements");
    split_refinements  = prm.get_integer("Split refinements");
    velocity_degree    = prm.get_integer("Velocity degree");
  }
  prm.leave_subsection();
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



void AdaptiveRefinementParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const AdaptiveRefinementParameters d;
  prm.enter_subsection("Mesh");
  prm.enter_subsection("Adaptive refinement");
  {
    prm.declare_entry("Cycles",
                      number_string(d.cycles),
                      Integer(0, 100),
                      "Adaptive refinement cycles after the first solve on the generated mesh "
                      "(0 = off): estimate, refine and coarsen, solve again with Newton started "
                      "from the transferred solution. Each cycle K writes "
                      "solution_cycle_K.pvtu (all cycles: solution_cycles.pvd) and one row of "
                      "refinement.csv; the last cycle also the usual outputs. Flow model = swirl "
                      "only.");
    prm.declare_entry("Refine fraction",
                      number_string(d.refine_fraction),
                      Double(0, 1),
                      "Share of the cells ('Strategy = fixed number') or of the summed "
                      "indicator ('fixed fraction') that is refined per cycle [-], 0..1.");
    prm.declare_entry("Coarsen fraction",
                      number_string(d.coarsen_fraction),
                      Double(0, 1),
                      "The same for coarsening (cells of the smallest indicator; only cells "
                      "made by refinement can be coarsened) [-], 0..1; Refine fraction + "
                      "Coarsen fraction <= 1.");
    prm.declare_entry("Indicator",
                      enum_name(d.indicator, indicator_names()),
                      Selection(selection_of(indicator_names())),
                      "Cell-wise indicator: 'kelly' (Kelly estimator of u_theta, v_y on the "
                      "planar cell; zero normal derivative on the free surface), 'strain rate' "
                      "(cell diameter h_K times the rms strain rate gdot of the cell, Eq. 2.4: "
                      "the velocity difference across the cell) or 'band' (max - min of the "
                      "normalised velocity omega = u_theta / (2 pi r f), v_y / v on the planar "
                      "cell, in the cell: the share of the 0..1 band profile the erf fit of "
                      "Eq. 2.28 sees in one cell).");
    prm.declare_entry("Strategy",
                      enum_name(d.strategy, strategy_names()),
                      Selection(selection_of(strategy_names())),
                      "Cell selection (parallel::distributed::GridRefinement): 'fixed number' "
                      "(refine the 'Refine fraction' of the cells with the largest indicator: "
                      "the cells grow by a known factor, about 1 + 3 x fraction) or 'fixed "
                      "fraction' (refine the cells whose indicators sum to 'Refine fraction' of "
                      "the total).");
    prm.declare_entry("Maximum level",
                      number_string(d.maximum_level),
                      Integer(1, 20),
                      "No cell is refined beyond this refinement level of the coarse mesh "
                      "(Mesh/Global and Split refinements count), 1..20.");
  }
  prm.leave_subsection();
  prm.leave_subsection();
}



void AdaptiveRefinementParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Mesh");
  prm.enter_subsection("Adaptive refinement");
  {
    cycles           = prm.get_integer("Cycles");
    refine_fraction  = prm.get_double("Refine fraction");
    coarsen_fraction = prm.get_double("Coarsen fraction");
    indicator =
        parse_enum("Mesh/Adaptive refinement/Indicator", prm.get("Indicator"), indicator_names());
    strategy =
        parse_enum("Mesh/Adaptive refinement/Strategy", prm.get("Strategy"), strategy_names());
    maximum_level = prm.get_integer("Maximum level");
  }
  prm.leave_subsection();
  prm.leave_subsection();
  if (!(refine_fraction >= 0.0 && refine_fraction <= 1.0))
    throw_out_of_range(
        "Mesh/Adaptive refinement/Refine fraction", refine_fraction, "it must lie in [0, 1]");
  if (!(coarsen_fraction >= 0.0 && coarsen_fraction <= 1.0 - refine_fraction))
    throw_out_of_range("Mesh/Adaptive refinement/Coarsen fraction",
                       coarsen_fraction,
                       "it must lie in [0, 1 - 'Refine fraction'] = [0, " +
                           number_string(1.0 - refine_fraction) + "]");
}



void NonlinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const NonlinearSolverParameters d;
  prm.enter_subsection("Nonlinear solver");
  {
    prm.declare_entry("Tolerance",
                      number_string(d.tolerance),
                      Double(0),
                      "Convergence criterion of the final stage: Euclidean norm of the momentum "
                      "residual at the free degrees of freedom divided by that of the boundary "
                      "reactions (scale free) [-]. Must be > 0.");
    prm.declare_entry("Stage tolerance",
                      number_string(d.stage_tolerance),
                      Double(0),
                      "The same criterion for the intermediate continuation stages [-].");
    prm.declare_entry("Maximum iterations",
                      number_string(d.max_iterations),
                      Integer(1, 10000),
                      "Newton steps allowed per continuation stage.");
    prm.declare_entry("Picard iterations",
                      number_string(d.picard_iterations),
                      Integer(0, 1000),
                      "Fixed-viscosity (Picard) steps before Newton in the first stage.");
    prm.declare_entry("Continuation start strain rate floor",
                      number_string(d.continuation_start_floor),
                      Double(0),
                      "Strain-rate floor gdot_0 [1/s] of the first continuation stage; the "
                      "floor is then divided by 1/'Continuation factor' per stage down to "
                      "'Rheology/Regularization/Strain rate floor'. A value <= the final floor "
                      "disables continuation.");
    prm.declare_entry("Continuation factor",
                      number_string(d.continuation_factor),
                      Double(0, 1),
                      "Ratio of successive strain-rate floors, 0 < factor < 1 [-].");
    prm.declare_entry("Line search",
                      number_string(d.line_search),
                      Bool(),
                      "Backtracking line search on the residual norm (Armijo condition).");
    prm.declare_entry("Minimum step length",
                      number_string(d.min_step_length),
                      Double(0, 1),
                      "Smallest step length of the line search before the step is taken "
                      "anyway [-].");
    prm.declare_entry("Step tolerance",
                      number_string(d.step_tolerance),
                      Double(0),
                      "Relative step criterion ||dx|| / ||x|| [-] for a residual at its "
                      "round-off floor: when the line search finds no decrease along the Newton "
                      "direction, the iterate is accepted as converged if the full Newton update "
                      "is below this fraction of the solution and the residual ratio is below "
                      "'Step tolerance residual factor' times the criterion (a "
                      "'converged_step' row in convergence.csv). 0 disables it.");
    prm.declare_entry("Step tolerance residual factor",
                      number_string(d.step_residual_factor),
                      Double(1),
                      "How far above 'Tolerance' (or 'Stage tolerance') the residual ratio may "
                      "be for the step criterion to apply [-], >= 1.");
    prm.declare_entry("Pressure iterations",
                      number_string(d.pressure_iterations),
                      Integer(1, 1000),
                      "Outer iterations between the flow and the lithostatic pressure when the "
                      "volume fraction comes from the closure (Rheology/Volume fraction/Model = "
                      "closure).");
    prm.declare_entry("Pressure tolerance",
                      number_string(d.pressure_tolerance),
                      Double(0),
                      "Relative change of the bottom pressure that ends the volume-fraction "
                      "iteration [-].");
  }
  prm.leave_subsection();
}



void NonlinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Nonlinear solver");
  {
    tolerance                = prm.get_double("Tolerance");
    stage_tolerance          = prm.get_double("Stage tolerance");
    max_iterations           = prm.get_integer("Maximum iterations");
    picard_iterations        = prm.get_integer("Picard iterations");
    continuation_start_floor = prm.get_double("Continuation start strain rate floor");
    continuation_factor      = prm.get_double("Continuation factor");
    line_search              = prm.get_bool("Line search");
    min_step_length          = prm.get_double("Minimum step length");
    step_tolerance           = prm.get_double("Step tolerance");
    step_residual_factor     = prm.get_double("Step tolerance residual factor");
    pressure_iterations      = prm.get_integer("Pressure iterations");
    pressure_tolerance       = prm.get_double("Pressure tolerance");
  }
  prm.leave_subsection();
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



void LinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const LinearSolverParameters d;
  prm.enter_subsection("Linear solver");
  {
    prm.declare_entry("Type",
                      d.type,
                      Selection("cg-amg|fgmres-block|direct"),
                      "Linear solver of each Newton step: 'cg-amg' (conjugate gradients with "
                      "algebraic multigrid; swirl mode), 'fgmres-block' (FGMRES with the block "
                      "preconditioner: AMG on velocity, 1/eta-weighted pressure mass matrix for "
                      "the Schur complement; full mode) or 'direct' (sparse LU, small problems). "
                      "The iterative choice that does not fit the mode is mapped to the one that "
                      "does.");
    prm.declare_entry(
        "Relative tolerance",
        number_string(d.relative_tolerance),
        Double(0, 1),
        "Residual reduction of the linear solver per Newton step [-]: the lower bound of the "
        "Eisenstat-Walker-type forcing min(1e-3, residual ratio) used in each step.");
    prm.declare_entry("Maximum iterations",
                      number_string(d.max_iterations),
                      Integer(1, 100000),
                      "Iteration cap of the linear solver.");
  }
  prm.leave_subsection();
}



void LinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Linear solver");
  {
    type               = prm.get("Type");
    relative_tolerance = prm.get_double("Relative tolerance");
    max_iterations     = prm.get_integer("Maximum iterations");
  }
  prm.leave_subsection();
  if (!(relative_tolerance > 0.0))
    throw_out_of_range("Linear solver/Relative tolerance", relative_tolerance, "it must be > 0");
}



void OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const OutputParameters d;
  prm.enter_subsection("Output");
  {
    prm.declare_entry("Directory",
                      d.directory,
                      dealii::Patterns::Anything(),
                      "Output directory of the run (created if needed).");
    prm.declare_entry("Shear band heights",
                      number_string(d.band_heights),
                      Integer(30, 100000),
                      "Number N of heights z = H k / N, k = 1..N, of shear_band.csv (>= 30).");
    prm.declare_entry("Radial samples",
                      number_string(d.radial_samples),
                      Integer(10, 1000000),
                      "Samples of omega(r) per height, uniform in [R_i, R_o], for the erf fit.");
    prm.declare_entry("Write fields",
                      number_string(d.write_fields),
                      Bool(),
                      "Write solution.pvtu/.vtu with all fields for ParaView.");
    prm.declare_entry("Write HDF5",
                      number_string(d.write_hdf5),
                      Bool(),
                      "Also write solution.h5 + solution.xdmf.");
    prm.declare_entry("Quiet",
                      number_string(d.quiet),
                      Bool(),
                      "No per-iteration output on the terminal (convergence.csv is written "
                      "anyway).");
    prm.declare_entry("Plot",
                      number_string(d.plot),
                      Bool(),
                      "granflow solve and refine write band.png (omega in r-z with the band, "
                      "R_c(z), W(z)); needs python3 with matplotlib, skipped with a notice "
                      "otherwise. The environment variable GRANFLOW_PLOTS=0 also turns it off.");
  }
  prm.leave_subsection();
}



void OutputParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Output");
  {
    directory      = prm.get("Directory");
    band_heights   = prm.get_integer("Shear band heights");
    radial_samples = prm.get_integer("Radial samples");
    write_fields   = prm.get_bool("Write fields");
    write_hdf5     = prm.get_bool("Write HDF5");
    quiet          = prm.get_bool("Quiet");
    plot           = prm.get_bool("Plot");
  }
  prm.leave_subsection();
  if (directory.empty())
    throw InputError("Parameter 'Output/Directory' is empty: give a directory name.");
}



void SolverParameters::declare_parameters(dealii::ParameterHandler &prm)
{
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
