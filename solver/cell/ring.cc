// The split-bottom ring cell (DESIGN 3.2): u_theta(r, z) on the r-z half plane of the annulus
// R_i < r < R_o, 0 < z < H; outer wall and outer bottom rotate, inner wall and inner bottom are
// static.
#include "solver/cell/cell.h"
#include "solver/mesh_file.h"
#include "solver/run.h"
#include "solver/split_bottom_mesh.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

namespace
{
class RingCell : public Cell
{
public:
  explicit RingCell(const SolverParameters &parameters)
      : Cell(parameters)
      , geo(parameters.geometry)
      , f(parameters.rotation_frequency)
  {
  }

  std::string name() const override { return "ring"; }

  std::string description() const override
  {
    std::ostringstream s;
    s << "ring cell, R_o = " << geo.outer_radius << " m, H = " << geo.filling_height << " m";
    if (!parameters.mesh.file.empty())
      s << ", mesh " << std::filesystem::path(parameters.mesh.file).filename().string();
    return s.str();
  }

  SwirlSolver::CoordinateSystem coordinates() const override
  {
    return SwirlSolver::CoordinateSystem::axisymmetric;
  }

  SwirlSolver::MeshGenerator mesh_generator() const override
  {
    if (parameters.mesh.file.empty())
      return [geo = geo, mesh = parameters.mesh](Triangulation<2> &tria)
      { make_split_bottom_mesh(tria, geo, mesh); };
    // A Gmsh file of the r-z rectangle (meshes/README.md); with R_i = 0 the inner boundary is
    // the axis, where u_theta = 0 is imposed (the r-weighted weak form alone would leave it free).
    const double R_i = geo.inner_radius, R_o = geo.outer_radius, R_s = geo.split_radius,
                 H = geo.filling_height;
    MeshFileLayout layout{"r",
                          {"Geometry/Inner radius", R_i},
                          {"Geometry/Outer radius", R_o},
                          {"Geometry/Filling height", H},
                          {},
                          Point<2>(R_s, 0.0)};
    if (R_i > 0.0)
      layout.boundaries.push_back({boundary_id::inner_wall, "inner wall r = R_i", 0, R_i, 0.0, H});
    else
      layout.boundaries.push_back({boundary_id::axis, "axis r = 0", 0, 0.0, 0.0, H});
    layout.boundaries.push_back({boundary_id::outer_wall, "outer wall r = R_o", 0, R_o, 0.0, H});
    layout.boundaries.push_back(
        {boundary_id::inner_bottom, "inner bottom z = 0, r < R_s", 1, 0.0, R_i, R_s});
    layout.boundaries.push_back(
        {boundary_id::outer_bottom, "outer bottom z = 0, r > R_s", 1, 0.0, R_s, R_o});
    layout.boundaries.push_back({boundary_id::free_surface, "free surface z = H", 1, H, R_i, R_o});
    return [layout, mesh = parameters.mesh](Triangulation<2> &tria)
    { read_mesh_file(tria, mesh, layout); };
  }

  bool curved() const override { return true; }

  std::function<double(const Point<2> &)> boundary_velocity() const override
  {
    // DESIGN 3.2: static inner wall and inner bottom, rotating outer wall and outer bottom; the
    // split vertex itself gets the mean of the two sides.
    const CellGeometry g = geo;
    const double       F = f, R_s = geo.split_radius;
    return [=](const Point<2> &x)
    {
      const double tol = 1e-9 * g.outer_radius;
      const double u   = 2.0 * M_PI * F * x[0];
      if (std::abs(x[0] - g.outer_radius) < tol)
        return u;
      if (std::abs(x[1]) < tol)
        return std::abs(x[0] - R_s) < tol ? 0.5 * u : (x[0] > R_s ? u : 0.0);
      return 0.0;
    };
  }

  std::set<types::boundary_id> prescribed_boundaries() const override
  {
    return {boundary_id::inner_wall,
            boundary_id::outer_wall,
            boundary_id::inner_bottom,
            boundary_id::outer_bottom,
            boundary_id::axis};
  }
  std::set<types::boundary_id> moving_boundaries() const override
  {
    return {boundary_id::outer_wall, boundary_id::outer_bottom};
  }
  std::set<types::boundary_id> static_boundaries() const override
  {
    // The axis (id 5) carries no torque (zero lever arm): in neither set.
    return {boundary_id::inner_wall, boundary_id::inner_bottom};
  }
  std::set<types::boundary_id> free_surface() const override { return {boundary_id::free_surface}; }

  double height() const override { return geo.filling_height; }
  bool   supports_volume_fraction_closure() const override { return true; }

  std::string velocity_name() const override { return "u_theta"; }

  std::pair<std::string, LocalRheologyFields::VelocityMeasure> normalised_velocity() const override
  {
    const double F = f;
    // On the axis r = 0 of a disk cell (u_theta = 0 there) u_theta / r is its limit du/dr.
    return {"omega", [F](const Point<2> &x, const double u, const Tensor<1, 2> &grad) {
              return x[0] > 0 ? u / (2.0 * M_PI * x[0] * F) : grad[0] / (2.0 * M_PI * F);
            }};
  }

  LocalRheologyFields::StrainRate strain_rate() const override
  {
    // Eq. 2.4 in swirl form: gdot = |(du/dr - u/r, du/dz)| / 2; on the axis r = 0 of a disk
    // cell (u_theta = 0 there) u/r is its limit du/dr, and the DataOut vertices lie on it.
    return [](const Point<2> &x, const double u, const Tensor<1, 2> &grad)
    { return 0.5 * std::hypot(grad[0] - (x[0] > 0 ? u / x[0] : grad[0]), grad[1]); };
  }

  BandSamples band_samples(const unsigned int n) const override
  {
    const double R_i = geo.inner_radius, R_o = geo.outer_radius;
    // Stay a hair inside the domain so that every point has an owning cell.
    BandSamples s{std::vector<double>(n), R_i, R_o, 1e-9 * (R_o - R_i)};
    for (unsigned int j = 0; j < n; ++j)
      s.across[j] = R_i + s.eps + (R_o - R_i - 2 * s.eps) * j / (n - 1.0);
    return s;
  }

  std::string band_centre_note() const override { return "band centre R_c"; }

  std::map<std::string, std::string>
  velocity_profiles(const DoFHandler<2>   &dofs,
                    const Mapping<2>      &mapping,
                    const LA::MPI::Vector &velocity) const override
  {
    const double H = geo.filling_height;
    const auto   n = parameters.output.radial_samples;
    // omega(r) at the rotating bottom (z = 0), H/4, H/2 and the free surface (granflow compare),
    // and omega on a regular r-z grid (band.png and quick looks without ParaView).
    return {
        {"omega_profiles.csv",
         omega_profiles_csv(dofs, mapping, velocity, geo, {0.0, 0.25 * H, 0.5 * H, H}, n)},
        {"omega_field.csv", omega_profiles_csv(dofs, mapping, velocity, geo, field_heights(H), n)}};
  }

  void add_summary(nlohmann::json &j, const SolveReport &report) const override
  {
    const double H                        = geo.filling_height;
    const auto   mid                      = interpolate_band(report.bands, 0.5 * H);
    const auto  &surface                  = report.bands.back();
    j["torque_rotating_Nm"]               = report.torques.rotating;
    j["torque_static_Nm"]                 = report.torques.stationary;
    j["torque_relative_imbalance"]        = report.torques.relative_imbalance();
    j["torque_rotating_face_integral_Nm"] = report.torques.rotating_flux;
    j["torque_static_face_integral_Nm"]   = report.torques.static_flux;
    j["rotation_frequency_rps"]           = f;
    j["inner_radius_m"]                   = geo.inner_radius;
    j["split_radius_m"]                   = geo.split_radius;
    j["outer_radius_m"]                   = geo.outer_radius;
    j["filling_height_m"]                 = H;
    j["shear_band_heights"]               = report.bands.size();
    j["R_c_mid_height_m"]                 = mid.R_c;
    j["W_mid_height_m"]                   = mid.W;
    j["R_c_surface_m"]                    = surface.R_c;
    j["W_surface_m"]                      = surface.W;
  }

  std::string result_text(const SolveReport &report) const override
  {
    const double       H = geo.filling_height;
    std::ostringstream s;
    s << "torque " << report.torques.rotating << " N m (imbalance "
      << report.torques.relative_imbalance()
      << "), R_c(H/2) = " << band_length_text(interpolate_band(report.bands, 0.5 * H).R_c)
      << ", R_c(H) = " << band_length_text(report.bands.back().R_c)
      << ", W(H) = " << band_length_text(report.bands.back().W);
    return s.str();
  }

private:
  CellGeometry geo;
  double       f;
};
} // namespace



std::unique_ptr<Cell> make_ring_cell(const SolverParameters &parameters)
{
  return std::make_unique<RingCell>(parameters);
}
} // namespace granflow::solver
