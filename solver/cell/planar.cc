// The linear (planar) split-bottom cell of Ch. 6 (Fig. 6.1): v_y(x, z) on the x-z section, two
// 'L' shapes moving with -v/2 and +v/2, periodic in y.
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "solver/cell/cell.h"
#include "solver/mesh_file.h"
#include "solver/model/flow_model.h"
#include "solver/planar_mesh.h"
#include "solver/planar_run.h"
#include "solver/run.h"
#include "solver/staged_viscosity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
/** @brief The flow models and options the planar cell supports (v_y only, constant phi). */
void check_planar_options(const SolverParameters &parameters)
{
  if (parameters.mode != SolverParameters::Mode::swirl)
    throw InputError("Parameter 'Flow model' = full is not available with 'Cell' = planar; use "
                     "'Flow model' = swirl (the planar cell solves v_y(x, z)).");
  if (parameters.flow_model == SolverParameters::FlowModel::nonlocal)
    throw InputError("Parameter 'Flow model' = nonlocal is not available with 'Cell' = planar; "
                     "use 'Flow model' = swirl with 'Rheology/Model' = constant, mu(I) or "
                     "generalized.");
  if (parameters.rheology.volume_fraction_model ==
      rheology::RheologyParameters::VolumeFractionModel::closure)
    throw InputError("Parameter 'Rheology/Volume fraction/Model' = closure is available for "
                     "'Cell' = ring only; use 'constant' with 'Cell' = planar.");
}



class PlanarCell : public Cell
{
public:
  explicit PlanarCell(const SolverParameters &parameters)
      : Cell(parameters)
      , geo(parameters.planar)
  {
    check_planar_options(parameters);
  }

  std::string name() const override { return "planar"; }

  std::string description() const override
  {
    std::ostringstream s;
    s << "planar cell, L_x = " << geo.width << " m, H = " << geo.height
      << " m, v = " << geo.wall_velocity << " m/s";
    return s.str();
  }

  SwirlSolver::CoordinateSystem coordinates() const override
  {
    return SwirlSolver::CoordinateSystem::cartesian;
  }

  SwirlSolver::MeshGenerator mesh_generator() const override
  {
    if (parameters.mesh.file.empty())
      return [geo = geo, mesh = parameters.mesh](Triangulation<2> &tria)
      { make_planar_split_bottom_mesh(tria, geo, mesh); };
    // A Gmsh file of the x-z rectangle (meshes/README.md).
    namespace id           = planar_boundary_id;
    const double         a = 0.5 * geo.width, H = geo.height;
    const MeshFileLayout layout{"x",
                                {"Planar cell/Width (-Width/2)", -a},
                                {"Planar cell/Width (Width/2)", a},
                                {"Planar cell/Height", H},
                                {{id::left_wall, "left wall x = -L_x/2", 0, -a, 0.0, H},
                                 {id::right_wall, "right wall x = L_x/2", 0, a, 0.0, H},
                                 {id::left_bottom, "left bottom z = 0, x < 0", 1, 0.0, -a, 0.0},
                                 {id::right_bottom, "right bottom z = 0, x > 0", 1, 0.0, 0.0, a},
                                 {id::free_surface, "free surface z = H", 1, H, -a, a}},
                                Point<2>(0.0, 0.0)};
    return [layout, mesh = parameters.mesh](Triangulation<2> &tria)
    { read_mesh_file(tria, mesh, layout); };
  }

  bool curved() const override { return false; }

  std::function<double(const Point<2> &)> boundary_velocity() const override
  {
    // Fig. 6.1: the two 'L' shapes (wall + bottom half) move with -v/2 and +v/2.
    return [geo = geo](const Point<2> &x) { return geo.wall_velocity_at(x); };
  }

  std::set<types::boundary_id> prescribed_boundaries() const override
  {
    namespace id = planar_boundary_id;
    return {id::left_wall, id::right_wall, id::left_bottom, id::right_bottom};
  }
  std::set<types::boundary_id> moving_boundaries() const override
  {
    return {planar_boundary_id::right_wall, planar_boundary_id::right_bottom};
  }
  std::set<types::boundary_id> static_boundaries() const override
  {
    return {planar_boundary_id::left_wall, planar_boundary_id::left_bottom};
  }
  std::set<types::boundary_id> free_surface() const override
  {
    return {planar_boundary_id::free_surface};
  }

  double height() const override { return geo.height; }
  bool   supports_volume_fraction_closure() const override { return false; }

  std::string velocity_name() const override { return "v_y"; }

  std::pair<std::string, LocalRheologyFields::VelocityMeasure> normalised_velocity() const override
  {
    const double v = geo.wall_velocity;
    return {"v_y_over_v",
            [v](const Point<2> &, const double u, const Tensor<1, 2> &) { return u / v; }};
  }

  LocalRheologyFields::StrainRate strain_rate() const override
  {
    // Eq. 2.4, planar
    return [](const Point<2> &, double, const Tensor<1, 2> &grad) { return 0.5 * grad.norm(); };
  }

  BandSamples band_samples(const unsigned int n) const override
  {
    // A hair inside the domain so that every point has an owning cell; symmetric about x = 0.
    const double half = 0.5 * geo.width;
    BandSamples  s{std::vector<double>(n), -half, half, 1e-9 * geo.width};
    for (unsigned int j = 0; j < n; ++j)
      s.across[j] = (half - s.eps) * (2.0 * j / (n - 1.0) - 1.0);
    return s;
  }

  std::string band_centre_note() const override
  {
    return "band centre x_c, 0 at the split; A, B fit v_y / v";
  }

  std::map<std::string, std::string> velocity_profiles(const DoFHandler<2> &,
                                                       const Mapping<2> &,
                                                       const LA::MPI::Vector &) const override
  {
    return {};
  }

  void add_summary(nlohmann::json &j, const SolveReport &report) const override
  {
    const double H       = geo.height;
    const auto   mid     = interpolate_band(report.bands, 0.5 * H);
    const auto  &surface = report.bands.back();
    j["cell"]            = "planar";
    // Forces per unit length in y on the two 'L' shapes (reactions of the discrete residual;
    // they balance), and the face integrals of s_yn as a diagnostic.
    j["wall_force_positive_N_per_m"]               = report.torques.rotating;
    j["wall_force_negative_N_per_m"]               = report.torques.stationary;
    j["wall_force_relative_imbalance"]             = report.torques.relative_imbalance();
    j["wall_force_positive_face_integral_N_per_m"] = report.torques.rotating_flux;
    j["wall_force_negative_face_integral_N_per_m"] = report.torques.static_flux;
    j["width_m"]                                   = geo.width;
    j["height_m"]                                  = H;
    j["wall_velocity_m_per_s"]                     = geo.wall_velocity;
    j["x_c_mid_height_m"]                          = mid.R_c;
    j["W_mid_height_m"]                            = mid.W;
    j["x_c_surface_m"]                             = surface.R_c;
    j["W_surface_m"]                               = surface.W;
    j["shear_band_csv_R_c"]                        = "band centre x_c [m] (0 = split)";
  }

  std::string result_text(const SolveReport &report) const override
  {
    const double       H = geo.height;
    std::ostringstream s;
    s << "wall force " << report.torques.rotating << " N/m (imbalance "
      << report.torques.relative_imbalance()
      << "), x_c(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).R_c)
      << ", W(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).W)
      << ", W(H) = " << band_length_text(report.bands.back().W);
    return s.str();
  }

private:
  PlanarCellGeometry geo;
};
} // namespace



std::unique_ptr<Cell> make_planar_cell(const SolverParameters &parameters)
{
  return std::make_unique<PlanarCell>(parameters);
}



std::unique_ptr<SwirlSolver> make_planar_solver(const SolverParameters &parameters,
                                                const MPI_Comm          comm)
{
  const auto  cell   = make_planar_cell(parameters);
  const auto &rh     = parameters.rheology;
  auto        solver = make_swirl_solver(
      *cell,
      parameters,
      std::make_shared<StagedViscosity>(rh),
      [p = cell->lithostatic_pressure(LithostaticPressure::Representation::exact)](const double z)
      { return p(z); },
      comm);
  solver->make_mesh();
  return solver;
}



} // namespace granflow::solver



namespace granflow::solver
{
SolveReport solve_planar_split_bottom(const SolverParameters         &parameters,
                                      const dealii::ParameterHandler &prm,
                                      const ParameterInput           &input,
                                      const MPI_Comm                  comm)
{
  return solve_split_bottom(parameters, prm, input, comm);
}
} // namespace granflow::solver
