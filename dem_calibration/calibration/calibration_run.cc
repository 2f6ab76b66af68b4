#include "dem_calibration/calibration/calibration_run.h"

#include "core/build_info.h"
#include "core/input_error.h"
#include "core/parameter_entries.h"
#include "core/parameter_helpers.h"
#include "core/run_directory.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <sys/stat.h>


namespace granflow::calibration
{
namespace
{
nlohmann::json finite_or_null(const double x)
{
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}



nlohmann::json fit_json(const FitReport &f)
{
  nlohmann::json j;
  j["name"]      = f.name;
  j["model"]     = f.model;
  j["status"]    = f.status;
  j["n_points"]  = f.n_points;
  j["r_squared"] = finite_or_null(f.r_squared);
  j["rms"]       = finite_or_null(f.rms);
  for (const auto &p : f.parameters)
    j["coefficients"][p.name] = {{"value", p.value},
                                 {"standard_error", finite_or_null(p.error)},
                                 {"determined", p.determined},
                                 {"note", p.note}};
  return j;
}



nlohmann::json ensemble_json(const EnsembleResult &e, const std::vector<EnsembleRun> &runs)
{
  nlohmann::json j;
  j["conditions"] = nlohmann::json::array();
  for (const auto &c : e.conditions)
  {
    nlohmann::json names = nlohmann::json::array();
    for (const std::size_t k : c.runs)
      names.push_back(runs[k].name);
    j["conditions"].push_back(
        {{"rotation_frequency_rps", finite_or_null(c.condition.rotation_frequency)},
         {"fill_height_m", finite_or_null(c.condition.fill_height)},
         {"gravity_m_s2", finite_or_null(c.condition.gravity)},
         {"surface_tension_N_m", finite_or_null(c.condition.surface_tension)},
         {"runs", names}});
  }
  j["replicas"]         = e.replicas.size();
  j["replica_grouping"] = e.replica_grouping;
  j["replica_runs"]     = nlohmann::json::array();
  for (const auto &set : e.replicas)
  {
    nlohmann::json names = nlohmann::json::array();
    for (const std::size_t k : set)
      names.push_back(runs[k].name);
    j["replica_runs"].push_back(names);
  }
  j["coefficients"] = nlohmann::json::object();
  for (const auto &c : e.coefficients)
  {
    nlohmann::json values = nlohmann::json::array();
    for (const double v : c.replica_values)
      values.push_back(finite_or_null(v));
    j["coefficients"][c.name] = {{"value", c.value},
                                 {"fit_error", finite_or_null(c.fit_error)},
                                 {"replica_values", values},
                                 {"seed_spread", finite_or_null(c.seed_spread)},
                                 {"spread_over_fit_error", finite_or_null(c.spread_over_fit_error)},
                                 {"spread_exceeds_3_fit_errors", c.spread_exceeds_3_fit_errors},
                                 {"determined", c.determined},
                                 {"thesis_value", c.thesis}};
  }
  return j;
}



nlohmann::json creep_rate_law_json(const CreepRateLawFit &q)
{
  nlohmann::json j;
  j["per_rate"] = nlohmann::json::array();
  for (const auto &p : q.per_rate)
    j["per_rate"].push_back({{"rotation_frequency_rps", p.rotation_frequency},
                             {"Omega_rad_s", p.Omega},
                             {"I_star", finite_or_null(p.I_star)},
                             {"I_star_error", finite_or_null(p.I_star_error)},
                             {"points", p.points},
                             {"runs", p.runs},
                             {"determined", p.determined},
                             {"note", p.note}});
  j["alpha1_held"]      = finite_or_null(q.alpha1);
  j["exponent"]         = finite_or_null(q.exponent);
  j["exponent_error"]   = finite_or_null(q.exponent_error);
  j["I_star_ref"]       = finite_or_null(q.I_star_ref);
  j["I_star_ref_error"] = finite_or_null(q.I_star_ref_error);
  j["Omega_ref_rad_s"]  = finite_or_null(q.Omega_ref);
  j["reduced_chi2"]     = finite_or_null(q.reduced_chi2);
  j["rates_fitted"]     = q.rates_fitted;
  j["used"]             = q.used;
  j["reason"]           = q.reason;
  return j;
}



struct RunData
{
  CGTable        table;
  nlohmann::json summary;
};



RunData read_run(const std::string &dir)
{
  RunData    r;
  const auto csv  = dir + "/cg_fields.csv";
  const auto json = dir + "/cg_summary.json";
  r.table         = read_cg_table(csv);
  std::ifstream in(json);
  if (!in)
    throw InputError("cannot open '" + json + "' (written by granflow cg next to cg_fields.csv).");
  try
  {
    in >> r.summary;
  }
  catch (const std::exception &e)
  {
    throw InputError("'" + json + "' is not valid JSON: " + e.what());
  }
  return r;
}
} // namespace



// Every entry once: declare_parameters and parse_parameters both run this list (found by
// argument-dependent lookup from core/parameter_entries.h). Nonlocal fit is its own block.
template <class Entries>
static void entries(Entries &e, CalibrationParameters &p)
{
  using namespace dealii::Patterns;
  e.enter("Input");
  {
    e("Dry runs",
      p.dry_runs,
      List(Anything()),
      "Output directories of 'granflow cg' for dry runs (each with "
      "cg_fields.csv and cg_summary.json), comma-separated.");
    e("Wet runs",
      p.wet_runs,
      List(Anything()),
      "Output directories of 'granflow cg' for wet (cohesive) runs; used for "
      "f_c (Eq. 2.21) and Mohr-Coulomb (Eq. 4.17).");
    e("Band run",
      p.band_run,
      Anything(),
      "Run whose bands go to dem_shear_band.csv; empty: the first dry run (else "
      "the first wet run).");
  }
  e.leave();

  e.enter("Selection");
  {
    e("r min",
      p.fits.selection.r_min,
      Double(0),
      "Inner wall cut-off r_min [m] "
      "(Sec. 2.2.4: 0.045).");
    e("r max", p.fits.selection.r_max, Double(0), "Outer wall cut-off r_max [m] (0.105).");
    e("z min", p.fits.selection.z_min, Double(), "Bottom cut-off z_min [m] (0.004).");
    e("z max", p.fits.selection.z_max, Double(), "Free-surface cut-off z_max [m] (0.035).");
    e("Centre fraction",
      p.fits.selection.centre_fraction,
      Double(0, 1),
      "Band centre: gdot > this times gdot_max(z) (0.8).");
    e("Tail fraction",
      p.fits.selection.tail_fraction,
      Double(0, 1),
      "Critical state incl. tails: gdot > this times gdot_max(z) (0.1).");
    e("Minimum volume fraction",
      p.fits.selection.min_volume_fraction,
      Double(0, 1),
      "Nodes with a smaller solid fraction are ignored.");
  }
  e.leave();

  e.enter("Fits");
  {
    e("Softness minimum pg_star",
      p.fits.softness_min_pg_star,
      Double(0),
      "f_p (Eq. 2.12) is fitted on band-centre data with p_g* above this (4).");
    e("Fit softness exponent",
      p.fits.fit_softness_exponent,
      Bool(),
      "Also fit beta of f_p; the thesis keeps 0.5 (too small a p* range).");
    e("mu_I minimum pg_star",
      p.fits.mu_I_min_pg_star,
      Double(0),
      "mu_I (Eq. 2.14) is fitted on band-centre data with p_g* above this.");
    e("Creep minimum p_star",
      p.fits.creep_min_p_star,
      Double(0),
      "f_q (Eq. 2.17) is fitted on the tails with p* above this (Fig. 2.7: "
      "0.003).");
    e("Mohr-Coulomb minimum pg_star",
      p.fits.mohr_coulomb_min_pg_star,
      Double(0),
      "tau = mu p + c (Eq. 4.17) on band-centre data with p_g* above this.");
    e("Joint refinement",
      p.fits.joint_refinement,
      Bool(),
      "After the sequential fits, refine all determined dry coefficients "
      "together with the full law (Eq. 2.22) on all critical-state data.");
    e("Maximum relative error",
      p.fits.options.max_relative_error,
      Double(0),
      "A coefficient with a larger relative standard error counts as not "
      "determined and keeps its thesis value.");
  }
  e.leave();

  e.enter("Shear band");
  {
    e("r min",
      p.band_r_min,
      Double(0),
      "Radial range of the erf fits [m]; r max <= r min: "
      "the whole grid.");
    e("r max", p.band_r_max, Double(0), "See 'r min' [m].");
    e("z min",
      p.band_z_min,
      Double(),
      "Height range of the W(z) fit (Eq. 2.34) [m]; "
      "z max <= z min: (0, H].");
    e("z max", p.band_z_max, Double(), "See 'z min' [m].");
  }
  e.leave();

  e.enter("Output");
  {
    e("Directory",
      p.output_directory,
      FileName(),
      "Output directory (relative to the working directory).");
    e("Plot",
      p.plot,
      Bool(),
      "Plot each fit with its data (PNG, needs Python 3 with matplotlib; "
      "skipped with a warning otherwise).");
    e("Python", p.python, FileName(), "Python interpreter for plots.");
    e("Plot script",
      p.plot_script,
      FileName(),
      "Plot script; empty: plot_calibration.py of granflow's scripts (the "
      "installed ones, or scripts/ of the source tree; GRANFLOW_SCRIPTS_DIR "
      "overrides).");
  }
  e.leave();
}



void CalibrationParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  declare_entries<CalibrationParameters>(prm, 10);
  NonlocalFitParameters::declare_parameters(prm);
}



void CalibrationParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  parse_entries(prm, *this);
  nonlocal_fit.parse_parameters(prm);
  const SelectionSettings &s = fits.selection;

  if (dry_runs.empty() && wet_runs.empty())
    throw InputError("Parameters 'Input/Dry runs' and 'Input/Wet runs' are both empty: give at "
                     "least one output directory of granflow cg.");
  if (!(s.r_max > s.r_min))
    throw_out_of_range("Selection/r max",
                       s.r_max,
                       "it must exceed 'Selection/r min' = " + number_string(s.r_min, 10));
  if (!(s.z_max > s.z_min))
    throw_out_of_range("Selection/z max",
                       s.z_max,
                       "it must exceed 'Selection/z min' = " + number_string(s.z_min, 10));
  if (!(s.centre_fraction > s.tail_fraction))
    throw_out_of_range(
        "Selection/Centre fraction", s.centre_fraction, "it must exceed 'Selection/Tail fraction'");
  if (!(fits.options.max_relative_error > 0.0))
    throw InputError("Parameter 'Fits/Maximum relative error' must be > 0.");
  if (output_directory.empty())
    throw InputError("Parameter 'Output/Directory' is empty.");
  // Values first, then the files they name.
  for (const auto &[entry, list] :
       {std::pair{"Dry runs", &dry_runs}, std::pair{"Wet runs", &wet_runs}})
    for (const auto &dir : *list)
      if (!std::filesystem::exists(std::filesystem::path(dir) / "cg_fields.csv"))
        throw InputError("Parameter 'Input/" + std::string(entry) + "': '" + dir +
                         "' holds no cg_fields.csv (give output directories of granflow cg).");
}



std::string calibrated_rheology_prm(const CalibrationResult  &result,
                                    const rheology::Material &m,
                                    const std::string        &nonlocal_block,
                                    const CreepRateLawFit    *creep)
{
  const bool         rate_law = creep != nullptr && creep->used;
  std::ostringstream out;
  out << std::setprecision(10);
  out << "# Rheology calibrated by granflow calibrate from coarse-grained DEM data.\n"
      << "# Each coefficient: fitted value (+- standard error, points, R^2), or the thesis value\n"
      << "# where the data could not determine it. Include it in a solver parameter file.\n"
      << "subsection Rheology\n"
      << "  set Model = generalized\n\n"
      << "  subsection Material\n"
      << "    set Particle diameter = " << m.particle_diameter << "\n"
      << "    set Particle density  = " << m.particle_density << "\n"
      << "    set Contact stiffness = " << m.contact_stiffness << "\n"
      << "    set Gravity           = " << m.gravity << "\n"
      << "    set Surface tension   = " << m.surface_tension << "\n"
      << "    set Contact angle     = " << m.contact_angle * 180.0 / M_PI << "\n"
      << "  end\n\n"
      << "  subsection Friction\n";
  for (const auto &c : result.table)
  {
    std::ostringstream comment;
    comment << std::setprecision(3);
    if (c.determined)
      comment << "+- " << c.error << " (" << c.n_points << " points, R^2 = " << c.r_squared << ", "
              << c.fit << ")";
    else
      comment << "thesis value: " << c.note;
    if (rate_law && c.name == "I_star")
    {
      std::ostringstream law;
      law << std::setprecision(3) << "I*_ref at Omega_ref +- " << creep->I_star_ref_error << " ("
          << creep->rates_fitted << " rotation rates; pooled constant fit: " << c.value << " "
          << comment.str() << ")";
      out << "    # " << c.name << ": " << law.str() << "\n"
          << "    set " << std::left << std::setw(9) << c.name << " = " << creep->I_star_ref
          << "\n";
      continue;
    }
    out << "    # " << c.name << ": " << comment.str() << "\n"
        << "    set " << std::left << std::setw(9) << c.name << " = " << c.value << "\n";
  }
  if (rate_law)
  {
    std::ostringstream comment;
    comment << std::setprecision(3) << "n = " << creep->exponent << " +- " << creep->exponent_error;
    out << "    # creep rate law (Sec. 2.4): I*_eff = I_star (Omega/Omega_ref)^n, Omega = 2 pi f "
           "of the ring;\n"
        << "    # " << comment.str() << " from I* fitted per rotation rate\n"
        << "    set Creep rate exponent  = " << creep->exponent << "\n"
        << "    set Creep reference rate = " << creep->Omega_ref << "\n";
  }
  out << "  end\n\n"
      << "  subsection Volume fraction\n"
      << "    set Model = constant\n"
      << "    # mean solid fraction of the band-centre data\n"
      << "    set Constant volume fraction = "
      << std::min(std::max(result.mean_volume_fraction, 0.0), 1.0) << "\n"
      << "  end\n";
  if (!nonlocal_block.empty())
    out << "\n" << nonlocal_block;
  out << "end\n";
  return out.str();
}



std::string ensemble_table(const EnsembleResult &e)
{
  auto cell = [](const double x, const int precision)
  { return std::isfinite(x) ? number_string(x, precision) : std::string("-"); };
  std::ostringstream out;
  out << "  " << std::left << std::setw(10) << "coeff" << std::setw(13) << "pooled" << std::setw(11)
      << "fit error" << std::setw(11) << "spread" << std::setw(9) << "spr/err" << std::setw(6)
      << ">3err" << std::setw(11) << "thesis"
      << "replicas\n";
  for (const auto &c : e.coefficients)
  {
    std::string replicas;
    for (const double v : c.replica_values)
      replicas += (replicas.empty() ? "" : " ") + cell(v, 4);
    out << "  " << std::left << std::setw(10) << c.name << std::setw(13) << cell(c.value, 6)
        << std::setw(11) << (c.determined ? cell(c.fit_error, 3) : "(thesis)") << std::setw(11)
        << cell(c.seed_spread, 3) << std::setw(9) << cell(c.spread_over_fit_error, 3)
        << std::setw(6) << (c.spread_exceeds_3_fit_errors ? "YES" : "no") << std::setw(11)
        << cell(c.thesis, 4) << replicas << "\n";
  }
  return out.str();
}



CalibrationRunResult run_calibration(const CalibrationParameters    &par,
                                     const ParameterInput           &input,
                                     const dealii::ParameterHandler &prm)
{
  CalibrationRunResult     result;
  std::vector<StatePoint>  dry, wet;
  nlohmann::json           first_summary;
  std::vector<RunData>     runs;
  std::vector<std::string> run_names;
  std::vector<EnsembleRun> ensemble_runs;
  int                      run_index = 0;
  for (const auto *list : {&par.dry_runs, &par.wet_runs})
    for (const auto &dir : *list)
    {
      RunData    r      = read_run(dir);
      const bool is_wet = list == &par.wet_runs;
      auto       pts    = select_critical_state(r.table, par.fits.selection, is_wet, run_index++);
      std::cout << "calibrate: " << dir << ": " << pts.size() << " critical-state nodes"
                << (is_wet ? " (wet)" : "") << std::endl;
      (is_wet ? wet : dry).insert((is_wet ? wet : dry).end(), pts.begin(), pts.end());
      if (first_summary.is_null())
        first_summary = r.summary;
      EnsembleRun e;
      e.name   = dir;
      e.wet    = is_wet;
      e.points = std::move(pts);
      {
        // operating condition and seed; entries older cg summaries lack stay NaN / unset
        const auto number = [&](const char *section, const char *key)
        {
          const auto &j = r.summary;
          return j.contains(section) && j.at(section).contains(key) &&
                         j.at(section).at(key).is_number()
                     ? j.at(section).at(key).get<double>()
                     : std::numeric_limits<double>::quiet_NaN();
        };
        e.condition.rotation_frequency = number("geometry", "rotation_frequency");
        e.condition.fill_height        = number("geometry", "H");
        e.condition.gravity            = number("geometry", "gravity");
        e.condition.surface_tension    = number("material", "surface_tension");
        if (r.summary.contains("dem_seed") && r.summary.at("dem_seed").is_number_integer())
          e.dem_seed = r.summary.at("dem_seed").get<long long>();
      }
      ensemble_runs.push_back(std::move(e));
      run_names.push_back(dir);
      runs.push_back(std::move(r));
    }
  result.n_dry_points = dry.size();
  result.n_wet_points = wet.size();

  // Material of the Rheology block: that of the first run. The particle properties must be
  // the same in every run (one material is calibrated); gravity and surface tension may differ
  // (the thesis sweeps both), and the block then says which value it took.
  try
  {
    const struct
    {
      const char *section, *key, *name;
      bool        must_agree;
    } properties[] = {{"geometry", "mean_diameter", "mean particle diameter", true},
                      {"geometry", "particle_density", "particle density", true},
                      {"material", "contact_stiffness", "contact stiffness", true},
                      {"material", "contact_angle_deg", "contact angle", true},
                      {"geometry", "gravity", "gravity", false},
                      {"material", "surface_tension", "surface tension", false}};
    for (const auto &q : properties)
    {
      const double first = first_summary.at(q.section).at(q.key).get<double>();
      for (std::size_t k = 1; k < runs.size(); ++k)
      {
        const double other = runs[k].summary.at(q.section).at(q.key).get<double>();
        if (std::abs(other - first) <= 1e-9 * std::max(std::abs(first), std::abs(other)))
          continue;
        if (q.must_agree)
          throw InputError("the runs are of different materials: the " + std::string(q.name) +
                           " (cg_summary.json " + q.section + "/" + q.key + ") is " +
                           number_string(first, 10) + " in '" + run_names.front() + "' but " +
                           number_string(other, 10) + " in '" + run_names[k] +
                           "'; calibrate one material at a time.");
        std::cout << "calibrate: note: the runs differ in " << q.name << " (" << first << " in '"
                  << run_names.front() << "', " << other << " in '" << run_names[k]
                  << "'); the calibrated block takes " << first << " from the first run"
                  << std::endl;
        break;
      }
    }
    const auto &g                     = first_summary.at("geometry");
    const auto &mat                   = first_summary.at("material");
    result.material.particle_diameter = g.at("mean_diameter").get<double>();
    result.material.particle_density  = g.at("particle_density").get<double>();
    result.material.gravity           = g.at("gravity").get<double>();
    result.material.contact_stiffness = mat.at("contact_stiffness").get<double>();
    result.material.surface_tension   = mat.at("surface_tension").get<double>();
    result.material.contact_angle     = mat.at("contact_angle_deg").get<double>() * M_PI / 180.0;
  }
  catch (const nlohmann::json::exception &e)
  {
    throw InputError(std::string("cg_summary.json lacks geometry/material entries: ") + e.what());
  }

  result.rheology = calibrate_rheology(dry, wet, par.fits);
  // Seed spread (replica sets refitted) and I* per rotation rate; the pooled fit is unchanged.
  result.ensemble       = calibrate_ensemble(ensemble_runs, result.rheology, par.fits);
  result.creep_rate_law = fit_creep_rate_law(ensemble_runs, result.rheology.coefficients, par.fits);

  // DEM shear bands of the band run.
  const RunData *band = &runs.front();
  if (!par.band_run.empty())
    band = nullptr;
  std::size_t k = 0;
  for (const auto *list : {&par.dry_runs, &par.wet_runs})
    for (const auto &dir : *list)
    {
      if (!par.band_run.empty() && dir == par.band_run)
        band = &runs[k];
      ++k;
    }
  if (!band)
    band = &runs.emplace_back(read_run(par.band_run));
  const auto  &grid = band->summary.at("grid");
  const double H    = band->summary.at("geometry").at("H").get<double>();
  const double r_min =
      par.band_r_max > par.band_r_min ? par.band_r_min : grid.at("r_min").get<double>();
  const double r_max =
      par.band_r_max > par.band_r_min ? par.band_r_max : grid.at("r_max").get<double>();
  std::vector<DemBandRow> without_band;
  result.bands = extract_dem_shear_bands(
      band->table, r_min, r_max, par.fits.selection.min_volume_fraction, &without_band);
  const double z_lo = par.band_z_max > par.band_z_min ? par.band_z_min : 0.0;
  const double z_hi = par.band_z_max > par.band_z_min ? par.band_z_max : H;
  result.width_fit  = fit_width_profile(result.bands, H, z_lo, z_hi, par.fits.options);

  // Outputs.
  RunDirectory dir(par.output_directory);
  dir.record_parameters(input, prm);
  {
    std::vector<DemBandRow> all = result.bands;
    all.insert(all.end(), without_band.begin(), without_band.end());
    dir.write("dem_shear_band.csv", dem_shear_band_csv(all));
  }
  result.heights_without_band = without_band.size();
  // omega in the CG table is scaled by the rotation rate; older cg summaries do not carry it.
  const auto &band_geometry = band->summary.at("geometry");
  if (band_geometry.contains("rotation_frequency"))
    dir.write("dem_omega_profiles.csv",
              dem_omega_profiles_csv(band->table,
                                     result.bands,
                                     H,
                                     band_geometry.at("rotation_frequency").get<double>(),
                                     par.fits.selection.min_volume_fraction));
  else
    std::cerr << "calibrate: the band run's cg_summary.json has no geometry/rotation_frequency; "
                 "dem_omega_profiles.csv is not written\n";
  dir.write("calibrated_rheology.prm",
            calibrated_rheology_prm(result.rheology, result.material, "", &result.creep_rate_law));

  std::ostringstream data;
  data << "# units: r, z [m]; I, p_star, pg_star, Bo, mu [-]; p, tau [Pa]; gdot [1/s]; gdot_ratio "
          "[-] (gdot / gdot_max at z); phi [-]; wet [-] (1: a wet run); run [-] (index of the "
          "run); centre [-] (1: in the band-centre selection)\n"
       << "r,z,I,p_star,pg_star,Bo,mu,p,tau,gdot,gdot_ratio,phi,wet,run,centre\n"
       << std::setprecision(10);
  for (const auto *v : {&dry, &wet})
    for (const auto &q : *v)
      data << q.r << ',' << q.z << ',' << q.I << ',' << q.p_star << ',' << q.pg_star << ',' << q.Bo
           << ',' << q.mu << ',' << q.p << ',' << q.tau << ',' << q.gdot << ',' << q.gdot_ratio
           << ',' << q.phi << ',' << (q.wet ? 1 : 0) << ',' << q.run << ','
           << (q.gdot_ratio > par.fits.selection.centre_fraction ? 1 : 0) << '\n';
  dir.write("calibration_data.csv", data.str());

  // NGF amplitude A from the DEM widths: continuum solves of the band run's cell.
  if (par.nonlocal_fit.enabled)
  {
    DemCell cell;
    try
    {
      const auto &g         = band->summary.at("geometry");
      cell.H                = H;
      cell.mean_diameter    = g.at("mean_diameter").get<double>();
      cell.particle_density = g.at("particle_density").get<double>();
      cell.gravity          = g.at("gravity").get<double>();
      cell.kernel_width     = band->summary.value("width_m", 0.0);
      cell.volume_fraction  = std::min(std::max(result.rheology.mean_volume_fraction, 0.0), 1.0);
      if (par.nonlocal_fit.cell_from_dem)
      {
        cell.R_i                = g.at("R_i").get<double>();
        cell.R_s                = g.at("R_s").get<double>();
        cell.R_o                = g.at("R_o").get<double>();
        cell.rotation_frequency = g.at("rotation_frequency").get<double>();
      }
    }
    catch (const nlohmann::json::exception &e)
    {
      throw InputError(std::string("Nonlocal fit: cg_summary.json of the band run lacks the "
                                   "cell geometry (") +
                       e.what() +
                       "); give a continuum file of the same cell and set 'Nonlocal fit/Cell "
                       "from DEM run' = false.");
    }
    std::cout << "calibrate: nonlocal fit of A on " << par.nonlocal_fit.continuum_parameter_file
              << " (initial A = " << par.nonlocal_fit.initial_A << ", bounds ["
              << par.nonlocal_fit.A_min << ", " << par.nonlocal_fit.A_max << "])" << std::endl;
    result.nonlocal_fit     = run_nonlocal_width_fit(par.nonlocal_fit,
                                                 result.bands,
                                                 cell,
                                                 z_lo,
                                                 z_hi,
                                                 dir.file("calibrated_rheology.prm"),
                                                 dir.path());
    result.has_nonlocal_fit = true;
    dir.write("nonlocal_width_fit.csv", nonlocal_width_fit_csv(result.nonlocal_fit));
    dir.write("calibrated_rheology.prm",
              calibrated_rheology_prm(result.rheology,
                                      result.material,
                                      nonlocal_rheology_block(result.nonlocal_fit),
                                      &result.creep_rate_law));
  }

  nlohmann::json j;
  j["dry_runs"]             = par.dry_runs;
  j["wet_runs"]             = par.wet_runs;
  j["n_dry_points"]         = result.n_dry_points;
  j["n_wet_points"]         = result.n_wet_points;
  j["mean_volume_fraction"] = result.rheology.mean_volume_fraction;
  for (const auto &c : result.rheology.table)
    j["coefficients"][c.name] = {{"value", c.value},
                                 {"standard_error", finite_or_null(c.error)},
                                 {"n_points", c.n_points},
                                 {"r_squared", finite_or_null(c.r_squared)},
                                 {"determined", c.determined},
                                 {"fit", c.fit},
                                 {"thesis_value", c.thesis},
                                 {"note", c.note}};
  j["mu_o_wet"]     = {{"value", result.rheology.mu_o_wet.value},
                       {"standard_error", finite_or_null(result.rheology.mu_o_wet.error)},
                       {"determined", result.rheology.mu_o_wet.determined},
                       {"thesis_value", 0.15},
                       {"note", result.rheology.mu_o_wet.note}};
  j["mohr_coulomb"] = fit_json(result.rheology.mohr_coulomb);
  for (const auto &f : result.rheology.fits)
    j["fits"].push_back(fit_json(f));
  j["shear_band"] = {{"rows", result.bands.size()},
                     {"heights_without_band", result.heights_without_band},
                     {"H", H},
                     {"width_fit", fit_json(result.width_fit)},
                     {"thesis_beta", 0.6}};
  if (result.has_nonlocal_fit)
    j["nonlocal_fit"] = nonlocal_fit_json(result.nonlocal_fit, par.nonlocal_fit);
  j["ensemble"]       = ensemble_json(result.ensemble, ensemble_runs);
  j["creep_rate_law"] = creep_rate_law_json(result.creep_rate_law);
  add_build_info(j);
  dir.write("calibration.json", j.dump(2) + "\n");

  std::cout << "calibrate: " << dry.size() << " dry and " << wet.size()
            << " wet critical-state points; coefficients:\n";
  for (const auto &c : result.rheology.table)
    std::cout << "  " << std::left << std::setw(10) << c.name << " = " << std::setw(12) << c.value
              << (c.determined ? " +- " + number_string(c.error, 10)
                               : " (not determined: thesis value)")
              << "\n";
  if (result.has_nonlocal_fit)
  {
    const auto &f = result.nonlocal_fit.fit;
    std::cout << "calibrate: nonlocal fit: A = " << f.A << " +- " << f.A_error << " (" << f.n_points
              << " heights, chi^2/(n-1) = " << f.reduced_chi2 << ", rms " << f.rms * 1e3 << " mm, "
              << f.n_solves << " solves, " << result.nonlocal_fit.wall_time << " s): " << f.status
              << "\n";
    if (!f.converged)
      std::cerr << "calibrate: warning: the fit of A did not converge: " << f.status << std::endl;
  }
  std::cout << "calibrate: ensemble of " << result.ensemble.conditions.size()
            << " operating condition(s), " << result.ensemble.replicas.size() << " replica set(s) ("
            << result.ensemble.replica_grouping << "):\n"
            << ensemble_table(result.ensemble);
  {
    const auto &q = result.creep_rate_law;
    std::cout << "calibrate: creep rate law: ";
    for (const auto &p : q.per_rate)
      std::cout << "I*(" << p.rotation_frequency << " rev/s) = "
                << (p.determined
                        ? number_string(p.I_star, 4) + " +- " + number_string(p.I_star_error, 2)
                        : "not determined")
                << "; ";
    std::cout << q.reason << "\n";
  }
  std::cout << "calibrate: " << result.bands.size() << " band heights; wrote "
            << dir.file("calibration.json") << std::endl;

  if (par.plot)
  {
    const std::string script =
        par.plot_script.empty() ? scripts_directory() + "/plot_calibration.py" : par.plot_script;
    struct stat st;
    if (::stat(par.python.c_str(), &st) != 0 || ::stat(script.c_str(), &st) != 0)
      std::cerr << "calibrate: warning: plots skipped (" << par.python << " or " << script
                << " not found); CSV and JSON are written." << std::endl;
    else
    {
      const std::string command = "'" + par.python + "' '" + script + "' '" + dir.path() + "'";
      if (std::system(command.c_str()) != 0)
        std::cerr << "calibrate: warning: the plot script failed (is matplotlib installed?); CSV "
                     "and JSON are written."
                  << std::endl;
    }
  }
  return result;
}
} // namespace granflow::calibration
