#include "solver/migration/migration_run.h"

#include "solver/migration/analytic.h"
#include "solver/migration/migration_problem.h"
#include "solver/migration/shear_rate_profile.h"
#include "solver/split_bottom_run.h"

#include "core/build_info.h"
#include "core/csv_table.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/run_directory.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace granflow::migration
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();



// Run `granflow solve` on the flow parameter file (outputs in <directory>/flow) and return its
// shear band rows; the cell (ring: radii, height, rotation frequency; planar: width, height,
// wall velocity) of the flow replaces ours.
std::vector<BandSlice> solve_flow(MigrationParameters &p, double &frequency)
{
  dealii::ParameterHandler flow_prm;
  solver::SolverParameters flow;
  solver::SolverParameters::declare_parameters(flow_prm);
  ParameterInput flow_input;
  flow_input.parameter_file = p.flow_parameter_file;
  flow_input.overrides.push_back("Output/Directory=" +
                                 (std::filesystem::path(p.directory) / "flow").string());
  read_parameters(flow_prm, flow_input);
  flow.parse_parameters(flow_prm);
  const bool planar = flow.cell == solver::SolverParameters::Cell::planar;
  if (planar != (p.geometry == Geometry::planar))
    throw InputError("Parameter 'Cell/Geometry' = " + to_string(p.geometry) +
                     " does not match the flow parameter file '" + p.flow_parameter_file +
                     "' (Cell = " + (planar ? "planar" : "ring") + "); use the same cell in both.");
  const auto report = solver::solve_split_bottom(flow, flow_prm, flow_input, MPI_COMM_WORLD);

  if (planar)
  {
    p.width         = flow.planar.width;
    p.height        = flow.planar.height;
    p.velocity_jump = flow.planar.wall_velocity;
  }
  else
  {
    p.inner_radius = flow.geometry.inner_radius;
    p.outer_radius = flow.geometry.outer_radius;
    p.split_radius = flow.geometry.split_radius;
    p.height       = flow.geometry.filling_height;
  }
  frequency = flow.rotation_frequency;
  std::vector<BandSlice> rows;
  for (const auto &b : report.bands)
    if (b.fit_ok && b.fit_converged && b.W > 0 && std::isfinite(b.R_c))
      rows.push_back({b.z, b.R_c, b.W, std::abs(b.B)});
  if (rows.empty())
    throw ComputationError("the flow solve produced no shear band fit to drive the migration.");
  return rows;
}



std::unique_ptr<ShearRateProfile> make_profile(MigrationParameters &p)
{
  switch (p.source)
  {
    case ShearRateSource::prescribed:
    case ShearRateSource::constant:
      return std::make_unique<ShearRateProfile>(p);
    case ShearRateSource::shear_band_file:
      return std::make_unique<ShearRateProfile>(
          p, read_band_slices(p.shear_band_file), p.rotation_frequency);
    case ShearRateSource::solve:
    {
      double     frequency = 0.0;
      const auto rows      = solve_flow(p, frequency);
      p.validate();
      return std::make_unique<ShearRateProfile>(p, rows, frequency);
    }
  }
  return nullptr;
}



std::string pvd(const std::vector<std::pair<double, std::string>> &records)
{
  std::ostringstream s;
  dealii::DataOutBase::write_pvd_record(s, records);
  return s.str();
}
} // namespace



namespace
{
const std::vector<std::string> profiles_comments = {
    "units: t [s]; z [m]; x [m] (r in the ring cell); Q [m^3/m^3]",
    "Q along x (r) at the front heights z, every output time t; the samples of Eq. 6.2."};
const std::vector<std::string> conservation_comments = {
    "units: t [s]; total_liquid [m^2] (planar: int Q dx dz per unit depth) or [m^3] (ring: int "
    "Q r dr dz per radian), summed over the 1D problems with Reduction = 1d [m or m^2]; "
    "relative_change [-]"};
} // namespace



std::string liquid_front_csv(const std::vector<FrontRecord> &rows)
{
  CsvTable table({"t",
                  "z",
                  "band_centre",
                  "W",
                  "x_c_left",
                  "x_c_right",
                  "x_peak_left",
                  "x_peak_right",
                  "Q_max",
                  "Q_min"});
  for (const auto &r : rows)
    table.add_row({r.t,
                   r.z,
                   r.centre,
                   r.width,
                   r.front.left.centroid,
                   r.front.right.centroid,
                   r.front.left.peak,
                   r.front.right.peak,
                   r.front.Q_max,
                   r.front.Q_min});
  return table.to_string(
      {"granflow migrate: liquid front per height and time",
       "units: t [s]; z, band_centre, W, x_c_left, x_c_right, x_peak_left, x_peak_right [m]; "
       "Q_max, Q_min [m^3/m^3]",
       "x_c_*: Eq. 6.2 centroid of max(Q - Q_0, 0), distance from the band centre on the left "
       "(x < centre) and right side; x_peak_*: distance of the largest Q; nan where Q <= Q_0."});
}



MigrationReport run_migration(const MigrationParameters      &parameters,
                              const dealii::ParameterHandler &prm,
                              const ParameterInput           &input)
{
  const auto start = std::chrono::steady_clock::now();
  if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
    throw InputError("granflow migrate runs on one MPI rank (the problem is small); run it without "
                     "mpirun.");
  MigrationParameters p = parameters;
  p.validate();

  RunDirectory out(p.directory);
  for (const char *name : {"summary.json",
                           "liquid_front.csv",
                           "liquid_front.png",
                           "conservation.csv",
                           "drift_analytic.csv",
                           "fields.pvd"})
    std::filesystem::remove(out.file(name));
  std::filesystem::remove_all(out.file("fields"));

  const auto profile = make_profile(p);
  out.record_parameters(input, prm);

  // One 2D problem, or one 1D problem per front height (Eq. 6.3).
  const bool   one_dim = p.reduction == Reduction::one_dim;
  const double Q_0     = p.initial_density;
  const auto   initial = [&p, Q_0](const double x, const double z)
  {
    if (p.initial_condition == InitialCondition::uniform)
      return Q_0;
    const double dx = x - p.pulse_x, dz = p.pulse_z < 0 ? 0.0 : z - p.pulse_z;
    return Q_0 + p.pulse_amplitude *
                     std::exp(-(dx * dx + dz * dz) / (2.0 * p.pulse_width * p.pulse_width));
  };
  std::vector<std::unique_ptr<MigrationProblem>> problems;
  const std::size_t                              n_problems = one_dim ? p.front_heights.size() : 1;
  for (std::size_t k = 0; k < n_problems; ++k)
  {
    ProblemSetup s;
    s.dim                = one_dim ? 1 : 2;
    s.x_min              = p.x_min();
    s.x_max              = p.x_max();
    s.z_min              = 0.0;
    s.z_max              = p.height;
    s.z_fixed            = one_dim ? p.front_heights[k] : 0.0;
    s.cells_x            = p.cells_across;
    s.cells_z            = p.cells_vertical;
    s.degree             = p.degree;
    s.axisymmetric       = p.geometry == Geometry::ring;
    s.equation           = p.equation;
    s.liquid_diffusivity = p.liquid_diffusivity;
    s.shear_rate = [prof = profile.get()](double x, double z) { return prof->shear_rate(x, z); };
    s.initial    = initial;
    problems.push_back(std::make_unique<MigrationProblem>(s));
    problems.back()->set_time_step(p.time_step);
  }

  MigrationReport report;
  report.directory = out.path();
  report.n_steps   = p.n_steps();
  for (const auto &pr : problems)
  {
    report.n_dofs += pr->n_dofs();
    report.n_cells += pr->n_cells();
  }
  std::vector<double> totals0;
  for (const auto &pr : problems)
    totals0.push_back(pr->total_liquid());
  for (const double t : totals0)
    report.initial_total += t;

  std::vector<double> xs(p.samples_across);
  for (unsigned int k = 0; k < p.samples_across; ++k)
    xs[k] = p.x_min() + (p.x_max() - p.x_min()) * k / (p.samples_across - 1.0);

  CsvTable conservation({"t", "total_liquid", "relative_change"});
  // Q along x at the front heights, every output time: what the D_liq fit against coarse-grained
  // DEM profiles compares (Sec. 6.3.1 matches the liquid density, Fig. 6.3a)
  CsvTable                                                 profiles({"t", "z", "x", "Q"});
  std::vector<std::vector<std::pair<double, std::string>>> pvd_records(n_problems);
  if (p.write_fields)
    std::filesystem::create_directories(out.file("fields"));

  const unsigned int n_steps    = p.n_steps();
  const unsigned int per_output = p.steps_per_output();
  unsigned int       output     = 0;
  auto               record     = [&](const unsigned int step)
  {
    const double t = problems.front()->time();
    // Conservation (DESIGN 3.4): relative change of the total liquid of each problem.
    double total = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < n_problems; ++k)
    {
      const double now = problems[k]->total_liquid();
      total += now;
      worst = std::max(worst, std::abs(now - totals0[k]) / std::abs(totals0[k]));
    }
    report.max_conservation_error = std::max(report.max_conservation_error, worst);
    conservation.add_row({t, total, worst});

    for (std::size_t h = 0; h < p.front_heights.size(); ++h)
    {
      const double    z  = p.front_heights[h];
      const auto     &pr = *problems[one_dim ? h : 0];
      const BandSlice b  = profile->band(z);
      FrontRecord     r;
      r.t                         = t;
      r.z                         = z;
      r.centre                    = b.centre;
      r.width                     = b.width;
      const std::vector<double> Q = pr.sample(xs, z);
      r.front                     = liquid_front(xs, Q, b.centre, Q_0);
      report.fronts.push_back(r);
      for (std::size_t k = 0; k < xs.size(); ++k)
        profiles.add_row({t, z, xs[k], Q[k]});
    }

    if (p.write_fields && (output % p.fields_every == 0 || step == n_steps))
    {
      for (std::size_t k = 0; k < n_problems; ++k)
      {
        std::ostringstream name;
        name << "fields/migration";
        if (one_dim)
          name << "_z" << k;
        name << "_" << std::setw(5) << std::setfill('0') << output << ".vtu";
        out.write(name.str(), problems[k]->vtu());
        pvd_records[k].emplace_back(t, name.str());
        out.write(one_dim ? "fields_z" + std::to_string(k) + ".pvd" : std::string("fields.pvd"),
                  pvd(pvd_records[k]));
      }
    }

    if (!p.quiet)
    {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << "t = " << number_string(t, 4) << " s (step " << step << "/" << n_steps << ")";
      const auto &last = report.fronts.back();
      std::cout << "  z = " << number_string(last.z, 4)
                << ": x_c = " << number_string(last.front.right.centroid, 4)
                << " m, Q_max = " << number_string(last.front.Q_max, 4)
                << "  |dtotal|/total = " << number_string(worst, 2);
      if (step > 0)
        std::cout << "  ETA " << number_string(elapsed * (n_steps - step) / step, 3) << " s";
      std::cout << std::endl;
    }
    ++output;

    if (!(worst <= p.conservation_tolerance))
    {
      out.write("liquid_front.csv", liquid_front_csv(report.fronts));
      out.write("liquid_profiles.csv", profiles.to_string(profiles_comments));
      out.write("conservation.csv", conservation.to_string(conservation_comments));
      throw ComputationError("total liquid not conserved: relative change " +
                             number_string(worst, 3) + " at t = " + number_string(t, 4) +
                             " s exceeds 'Migration/Conservation "
                             "tolerance' = " +
                             number_string(p.conservation_tolerance, 3) + ".");
    }
  };

  record(0);
  for (unsigned int step = 1; step <= n_steps; ++step)
  {
    for (auto &pr : problems)
      pr->step();
    if (step % per_output == 0 || step == n_steps)
      record(step);
  }
  for (const auto &pr : problems)
    report.final_total += pr->total_liquid();

  out.write("liquid_front.csv", liquid_front_csv(report.fronts));
  out.write("liquid_profiles.csv", profiles.to_string(profiles_comments));
  out.write("conservation.csv", conservation.to_string(conservation_comments));

  // Drift only, planar, 1D, prescribed band: the numerical solution against Eq. 6.13.
  nlohmann::json drift_json;
  if (p.equation == Equation::drift && one_dim && p.geometry == Geometry::planar &&
      p.source == ShearRateSource::prescribed && p.initial_condition == InitialCondition::uniform)
  {
    CsvTable drift({"t", "z", "x", "Q", "Q_eq_6_13"});
    double   worst = 0.0;
    for (std::size_t h = 0; h < n_problems; ++h)
    {
      const double z  = p.front_heights[h];
      const double W  = profile->band(z).width;
      const auto   Qn = problems[h]->sample(xs, z);
      for (std::size_t k = 0; k < xs.size(); ++k)
      {
        const double t = problems[h]->time();
        const double Qa =
            analytic::drift_only_density(xs[k], t, W, p.velocity_jump, p.liquid_diffusivity, Q_0);
        drift.add_row({t, z, xs[k], Qn[k], Qa});
        worst = std::max(worst, std::abs(Qn[k] - Qa) / Q_0);
      }
    }
    report.drift_analytic_error = worst;
    out.write("drift_analytic.csv",
              drift.to_string({"units: t [s]; z, x [m]; Q, Q_eq_6_13 [m^3/m^3] (numerical and "
                               "Eq. 6.13)"}));
    drift_json["max_relative_error"] = worst;
  }

  report.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json summary;
  summary["geometry"]                        = to_string(p.geometry);
  summary["shear_rate_source"]               = to_string(p.source);
  summary["equation"]                        = to_string(p.equation);
  summary["reduction"]                       = to_string(p.reduction);
  summary["liquid_diffusivity_m2"]           = p.liquid_diffusivity;
  summary["initial_liquid_density"]          = Q_0;
  summary["time_step_s"]                     = p.time_step;
  summary["end_time_s"]                      = problems.front()->time();
  summary["n_steps"]                         = report.n_steps;
  summary["n_cells"]                         = report.n_cells;
  summary["n_dofs"]                          = report.n_dofs;
  summary["h_min_m"]                         = problems.front()->h_min();
  summary["total_liquid_initial"]            = report.initial_total;
  summary["total_liquid_final"]              = report.final_total;
  summary["max_relative_conservation_error"] = report.max_conservation_error;
  summary["conservation_tolerance"]          = p.conservation_tolerance;
  summary["wall_time_s"]                     = report.wall_time;
  if (!drift_json.is_null())
    summary["drift_vs_eq_6_13"] = drift_json;
  nlohmann::json heights = nlohmann::json::array();
  for (std::size_t h = 0; h < p.front_heights.size(); ++h)
  {
    const double   z = p.front_heights[h];
    const auto     b = profile->band(z);
    nlohmann::json j;
    j["z"]           = z;
    j["band_centre"] = b.centre;
    j["W"]           = std::isfinite(b.width) ? nlohmann::json(b.width) : nlohmann::json();
    if (std::isfinite(b.width))
    {
      j["initial_peak_sqrt1.5_W"]   = analytic::initial_peak_position(b.width);
      j["initial_centroid_sqrt2_W"] = analytic::initial_centroid_position(b.width);
    }
    // First and last rows of this height.
    const FrontRecord *first = nullptr, *last = nullptr;
    for (const auto &r : report.fronts)
      if (r.z == z)
      {
        if (!first && std::isfinite(r.front.right.centroid))
          first = &r;
        last = &r;
      }
    auto side = [](const FrontRecord *r)
    {
      nlohmann::json s;
      if (!r)
        return s;
      s["t"]                                                    = r->t;
      const std::vector<std::pair<const char *, double>> values = {
          {"x_c_left", r->front.left.centroid},
          {"x_c_right", r->front.right.centroid},
          {"x_peak_left", r->front.left.peak},
          {"x_peak_right", r->front.right.peak},
          {"Q_max", r->front.Q_max}};
      for (const auto &[key, v] : values)
        s[key] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
      return s;
    };
    j["first_front"] = side(first);
    j["final_front"] = side(last);
    heights.push_back(j);
  }
  summary["heights"] = heights;
  add_build_info(summary);
  out.write("summary.json", summary.dump(2) + "\n");
  return report;
}
} // namespace granflow::migration
