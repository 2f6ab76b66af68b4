#include "dem_calibration/calibration/nonlocal_width_fit.h"

#include "core/child_process.h"
#include "core/input_error.h"
#include "core/parameter_helpers.h"
#include "core/run_directory.h"
#include "dem_calibration/calibration/shear_bands.h"
#include "dem_calibration/compare/band_table.h"
#include "rheology/rheology_parameters.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace granflow::calibration
{
namespace
{
// 'Local law': the continuum file's own local part (false) or the calibrated law (true).
const std::vector<std::pair<std::string, bool>> local_law_names{{"continuum file", false},
                                                                {"calibrated", true}};



nlohmann::json finite_or_null(const double x)
{
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}



double chi_square(const WidthData &data, const std::vector<double> &W)
{
  double chi2 = 0.0;
  for (std::size_t i = 0; i < data.z.size(); ++i)
    chi2 += std::pow((W[i] - data.W[i]) / data.sigma[i], 2);
  return chi2;
}



// `granflow solve FILE --set ...` as a child process (calibration talks to the solver only
// through files); stdout and stderr go to log_file. Returns the exit code.
int run_solve(const std::string              &executable,
              const std::string              &parameter_file,
              const std::vector<std::string> &overrides,
              const std::string              &log_file)
{
  return run_solve_process("Nonlocal fit", executable, parameter_file, overrides, log_file);
}



// The last lines of a log, for error messages.
std::string log_tail(const std::string &file, const std::size_t n_lines = 6)
{
  std::ifstream            in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty())
      lines.push_back(line);
  std::string out;
  for (std::size_t k = lines.size() > n_lines ? lines.size() - n_lines : 0; k < lines.size(); ++k)
    out += "\n  " + lines[k];
  return out;
}



// The GSL minimizer calls a C function: C++ exceptions must not cross it, so they are kept here
// and rethrown after the GSL call returns.
struct Objective
{
  std::function<double(double)> f;
  std::exception_ptr            error;
};

double objective_for_gsl(const double x, void *data)
{
  auto *o = static_cast<Objective *>(data);
  try
  {
    return o->f(x);
  }
  catch (...)
  {
    o->error = std::current_exception();
    return std::numeric_limits<double>::quiet_NaN();
  }
}
} // namespace



void NonlocalFitParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  const NonlocalFitParameters d;
  prm.enter_subsection("Nonlocal fit");
  {
    prm.declare_entry("Enabled",
                      "false",
                      Bool(),
                      "Fit the nonlocal amplitude A (xi = A d / sqrt|mu - mu_s|) of the "
                      "nonlocal granular fluidity model to the DEM band widths W(z) of the band "
                      "run, by weighted least squares against continuum solves (granflow solve, "
                      "Rheology/Model = nonlocal) of the same cell.");
    prm.declare_entry("Continuum parameter file",
                      "",
                      Anything(),
                      "granflow solve parameter file of the NGF continuum run (mesh, numerics, "
                      "local law; e.g. parameter_files/split_bottom_nonlocal.prm). Required "
                      "when Enabled.");
    prm.declare_entry("Cell from DEM run",
                      "true",
                      Bool(),
                      "Override the file's geometry (R_i, R_s, R_o, H), rotation frequency, "
                      "particle diameter, density, gravity and constant volume fraction by "
                      "those of the DEM band run (its cg_summary.json and the mean band-centre "
                      "solid fraction). false: the file must describe the same cell.");
    prm.declare_entry("Local law",
                      "continuum file",
                      Selection(selection_of(local_law_names)),
                      "Local part of the NGF model: 'continuum file' (as the file sets it, "
                      "e.g. the glass-bead mu(I)) or 'calibrated' (the calibrated generalized "
                      "law of this run, Local law = generalized).");
    prm.declare_entry("Continuum overrides",
                      "",
                      Anything(),
                      "Extra assignments for every solve, 'Section/Name=value' separated by "
                      "';' (e.g. a coarser mesh: 'Mesh/Radial cells=24; Mesh/Vertical cells=10').");
    prm.declare_entry("z min",
                      "0",
                      Double(),
                      "Heights of the fit [m]: DEM band rows with z min <= z <= z max; "
                      "z max <= z min: the range of 'Shear band' (z min, z max), else (0, H].");
    prm.declare_entry("z max", "0", Double(), "See 'z min' [m].");
    prm.declare_entry(
        "Initial A", number_string(d.initial_A, 10), Double(0), "Start value of A [-].");
    prm.declare_entry("A min",
                      number_string(d.A_min, 10),
                      Double(0),
                      "Lower bound of the search for A [-] (> 0).");
    prm.declare_entry("A max",
                      number_string(d.A_max, 10),
                      Double(0),
                      "Upper bound of the search for A [-] (> A min).");
    prm.declare_entry("Tolerance",
                      number_string(d.tolerance, 10),
                      Double(0),
                      "Relative accuracy of A: Brent's bracket in ln A narrower than this "
                      "(in (0, 0.1]).");
    prm.declare_entry("Maximum solves",
                      std::to_string(d.maximum_solves),
                      Integer(5, 1000),
                      "Cap on the number of continuum solves of the fit (each is one granflow "
                      "solve).");
    prm.declare_entry("Minimum width error",
                      number_string(d.minimum_width_error, 10),
                      Double(0),
                      "Floor on the standard error sigma_W of a DEM width [m]: a nearly "
                      "noise-free erf fit must not take all the weight.");
    prm.declare_entry("Kernel correction",
                      "true",
                      Bool(),
                      "Compare sqrt(W^2 + 2 w^2) of the continuum with the DEM widths: the "
                      "coarse-graining kernel (standard deviation w per coordinate, "
                      "cg_summary.json width_m) broadens an erf band of width W to that.");
    prm.declare_entry("Continuum band heights",
                      std::to_string(d.continuum_band_heights),
                      Integer(30, 100000),
                      "Output/Shear band heights of the solves; the continuum W is "
                      "interpolated linearly to the DEM heights.");
    prm.declare_entry("Granflow executable",
                      "",
                      Anything(),
                      "Program run as '<it> solve FILE'; empty: this granflow executable.");
  }
  prm.leave_subsection();
}



void NonlocalFitParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Nonlocal fit");
  enabled                  = prm.get_bool("Enabled");
  continuum_parameter_file = prm.get("Continuum parameter file");
  cell_from_dem            = prm.get_bool("Cell from DEM run");
  calibrated_local_law =
      parse_enum("Nonlocal fit/Local law", prm.get("Local law"), local_law_names);
  continuum_overrides.clear();
  for (const auto &o : dealii::Utilities::split_string_list(prm.get("Continuum overrides"), ';'))
    if (!o.empty())
      continuum_overrides.push_back(o);
  z_min                  = prm.get_double("z min");
  z_max                  = prm.get_double("z max");
  initial_A              = prm.get_double("Initial A");
  A_min                  = prm.get_double("A min");
  A_max                  = prm.get_double("A max");
  tolerance              = prm.get_double("Tolerance");
  maximum_solves         = prm.get_integer("Maximum solves");
  minimum_width_error    = prm.get_double("Minimum width error");
  kernel_correction      = prm.get_bool("Kernel correction");
  continuum_band_heights = prm.get_integer("Continuum band heights");
  executable             = prm.get("Granflow executable");
  prm.leave_subsection();

  if (!enabled)
    return;
  const std::string s = "Parameter 'Nonlocal fit/";
  if (continuum_parameter_file.empty())
    throw InputError(s + "Continuum parameter file' is empty: give the granflow solve parameter "
                         "file of the NGF run (Rheology/Model = nonlocal), e.g. "
                         "parameter_files/split_bottom_nonlocal.prm.");
  if (!std::filesystem::is_regular_file(continuum_parameter_file))
    throw InputError(s + "Continuum parameter file' = '" + continuum_parameter_file +
                     "': no such file.");
  if (!(A_min > 0.0))
    throw_out_of_range("Nonlocal fit/A min", A_min, "it must be > 0");
  if (!(A_max > A_min))
    throw_out_of_range("Nonlocal fit/A max",
                       A_max,
                       "it must exceed 'Nonlocal fit/A min' = " + number_string(A_min, 10));
  if (!(initial_A >= A_min && initial_A <= A_max))
    throw_out_of_range("Nonlocal fit/Initial A",
                       initial_A,
                       "it must lie in [" + number_string(A_min, 10) + ", " +
                           number_string(A_max, 10) + "] ('A min', 'A max')");
  if (!(tolerance > 0.0 && tolerance <= 0.1))
    throw_out_of_range("Nonlocal fit/Tolerance", tolerance, "it must lie in (0, 0.1]");
  for (const auto &o : continuum_overrides)
    if (o.find('=') == std::string::npos || o.find('/') > o.find('='))
      throw InputError(s + "Continuum overrides' item '" + o +
                       "' is not of the form 'Section/Name=value'.");
  if (!executable.empty() && ::access(executable.c_str(), X_OK) != 0)
    throw InputError(s + "Granflow executable' = '" + executable + "': no such executable file.");
}



NonlocalFitResult fit_cooperativity_amplitude(const WidthData             &data,
                                              const WidthModel            &model,
                                              const NonlocalFitParameters &par)
{
  NonlocalFitResult result;
  result.n_points = data.z.size();
  if (result.n_points < 2)
    throw ComputationError("Nonlocal fit: " + std::to_string(result.n_points) +
                           " DEM band heights; the fit of A needs at least 2.");

  // chi^2 as a function of x = ln A (A > 0, and W depends on A over decades); every evaluation
  // is kept, so no solve is repeated.
  const double        x_lo = std::log(par.A_min), x_hi = std::log(par.A_max);
  bool                budget_exhausted = false;
  std::vector<double> evaluated_x;
  auto                evaluate = [&](const double x) -> double
  {
    for (std::size_t k = 0; k < evaluated_x.size(); ++k)
      if (evaluated_x[k] == x)
        return result.history[k].chi2;
    if (result.history.size() >= par.maximum_solves)
    {
      budget_exhausted = true;
      throw ComputationError("maximum solves reached");
    }
    WidthEvaluation e = model(std::exp(x));
    e.A               = std::exp(x);
    e.chi2            = chi_square(data, e.W);
    if (!std::isfinite(e.chi2))
      throw ComputationError("Nonlocal fit: the continuum widths at A = " + number_string(e.A, 10) +
                             " are not finite.");
    result.history.push_back(e);
    evaluated_x.push_back(x);
    return e.chi2;
  };

  try
  {
    // Downhill bracketing from the initial A, steps growing by the golden ratio.
    const double golden = 0.5 * (1.0 + std::sqrt(5.0));
    double       a = std::clamp(std::log(par.initial_A), x_lo, x_hi), fa = evaluate(a);
    double       b = a + std::log(1.5);
    if (b > x_hi)
      b = std::max(a - std::log(1.5), x_lo);
    double fb = evaluate(b);
    if (fb > fa)
    {
      std::swap(a, b);
      std::swap(fa, fb);
    }
    double c = b, fc = fb;
    for (;;)
    {
      c = std::clamp(b + golden * (b - a), x_lo, x_hi);
      if (c == b)
      {
        result.at_bound = true;
        break;
      }
      fc = evaluate(c);
      if (fc > fb)
        break;
      a  = b;
      fa = fb;
      b  = c;
      fb = fc;
    }

    if (!result.at_bound && fa > fb && fc > fb)
    {
      // Brent's method on the bracket (a, b, c).
      Objective    objective{evaluate, nullptr};
      gsl_function F;
      F.function                     = &objective_for_gsl;
      F.params                       = &objective;
      gsl_error_handler_t *old       = gsl_set_error_handler_off();
      gsl_min_fminimizer  *minimizer = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
      const double         lo = std::min(a, c), hi = std::max(a, c);
      const double         flo = a < c ? fa : fc, fhi = a < c ? fc : fa;
      int status = gsl_min_fminimizer_set_with_values(minimizer, &F, b, fb, lo, flo, hi, fhi);
      while (status == GSL_SUCCESS)
      {
        status = gsl_min_fminimizer_iterate(minimizer);
        ++result.brent_iterations;
        if (objective.error)
          break;
        if (status != GSL_SUCCESS)
          break;
        if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(minimizer),
                                  gsl_min_fminimizer_x_upper(minimizer),
                                  par.tolerance,
                                  0.0) == GSL_SUCCESS)
        {
          result.converged = true;
          break;
        }
      }
      gsl_min_fminimizer_free(minimizer);
      gsl_set_error_handler(old);
      if (objective.error)
        std::rethrow_exception(objective.error);
      if (!result.converged)
        result.status = std::string("Brent minimization stopped: ") + gsl_strerror(status);
    }
    else if (!result.at_bound)
      result.status = "chi^2 is flat between the bracketing points; the widths do not "
                      "determine A";
  }
  catch (const ComputationError &)
  {
    if (!budget_exhausted)
      throw;
    result.status = "stopped after 'Maximum solves' = " + std::to_string(par.maximum_solves) +
                    " solves before the tolerance was met";
  }

  const auto best     = std::min_element(result.history.begin(),
                                     result.history.end(),
                                     [](const auto &p, const auto &q) { return p.chi2 < q.chi2; });
  result.best         = *best;
  result.A            = best->A;
  result.chi2         = best->chi2;
  const double n      = static_cast<double>(result.n_points);
  result.reduced_chi2 = result.chi2 / (n - 1.0);
  double sum2         = 0.0;
  for (std::size_t i = 0; i < result.n_points; ++i)
    sum2 += std::pow(best->W[i] - data.W[i], 2);
  result.rms = std::sqrt(sum2 / n);
  if (result.at_bound)
    result.status =
        "the minimum of chi^2 lies at the bound 'Nonlocal fit/" +
        std::string(std::abs(std::log(result.A) - x_hi) < std::abs(std::log(result.A) - x_lo)
                        ? "A max"
                        : "A min") +
        "' = " + number_string(result.A, 10) + ": widen the bounds";

  // Standard error from the Gauss-Newton curvature: J_i = d r_i/dA, r_i = (W_i(A) - W_i)/sigma_i,
  // by central differences (two solves outside the budget, so the error is always reported).
  const double    h    = 0.01 * result.A;
  WidthEvaluation plus = model(result.A + h), minus = model(result.A - h);
  plus.A     = result.A + h;
  minus.A    = result.A - h;
  plus.chi2  = chi_square(data, plus.W);
  minus.chi2 = chi_square(data, minus.W);
  result.history.push_back(plus);
  result.history.push_back(minus);
  double JtJ = 0.0;
  for (std::size_t i = 0; i < result.n_points; ++i)
    JtJ += std::pow((plus.W[i] - minus.W[i]) / (2.0 * h) / data.sigma[i], 2);
  result.n_solves = result.history.size();
  if (JtJ > 0.0)
  {
    result.A_error_unscaled = 1.0 / std::sqrt(JtJ);
    result.A_error          = result.A_error_unscaled * std::sqrt(result.reduced_chi2);
  }
  if (result.status.empty())
    result.status = "ok";
  return result;
}



NonlocalWidthFitOutput run_nonlocal_width_fit(const NonlocalFitParameters   &par,
                                              const std::vector<DemBandRow> &bands,
                                              const DemCell                 &cell,
                                              const double                   z_min,
                                              const double                   z_max,
                                              const std::string &calibrated_rheology_file,
                                              const std::string &output_directory)
{
  namespace fs = std::filesystem;
  NonlocalWidthFitOutput out;
  const double           z_lo = par.z_max > par.z_min ? par.z_min : z_min;
  const double           z_hi = par.z_max > par.z_min ? par.z_max : z_max;
  for (const auto &b : bands)
    if (b.z >= z_lo && b.z <= z_hi && std::isfinite(b.W_error) && std::isfinite(b.W))
    {
      out.data.z.push_back(b.z);
      out.data.W.push_back(b.W);
      out.data.sigma.push_back(std::max(b.W_error, par.minimum_width_error));
    }
  if (out.data.z.size() < 2)
    throw InputError("Nonlocal fit: only " + std::to_string(out.data.z.size()) +
                     " DEM band heights with a width and its error lie in z = [" +
                     number_string(z_lo, 10) + ", " + number_string(z_hi, 10) +
                     "] m; widen 'Nonlocal fit/z min' and 'z max' (at least 2 needed).");
  if (!(par.minimum_width_error > 0.0))
    for (const double s : out.data.sigma)
      if (!(s > 0.0))
        throw InputError("Nonlocal fit: a DEM width has a zero standard error; set "
                         "'Nonlocal fit/Minimum width error' > 0.");
  const double w = par.kernel_correction ? cell.kernel_width : 0.0;

  // The parameter file of every solve: the user's file, then the DEM cell.
  const fs::path dir = fs::absolute(fs::path(output_directory) / "nonlocal_fit");
  fs::create_directories(dir);
  std::ostringstream prm;
  prm << std::setprecision(12)
      << "# Continuum (NGF) runs of the A fit of granflow calibrate: the given file, then the\n"
      << "# DEM run's cell. Each solve adds --set Rheology/Nonlocal/A=... and its directory.\n"
      << "include " << fs::absolute(par.continuum_parameter_file).string() << "\n";
  if (par.calibrated_local_law)
    prm << "# the calibrated generalized law as the local part\n"
        << "include " << fs::absolute(calibrated_rheology_file).string() << "\n"
        << "subsection Rheology\n  set Model = nonlocal\n  subsection Nonlocal\n"
        << "    set Local law = generalized\n  end\nend\n";
  else
    prm << "subsection Rheology\n  set Model = nonlocal\nend\n";
  if (par.cell_from_dem)
    prm << "# the DEM band run's cell (cg_summary.json) and mean band-centre solid fraction\n"
        << "subsection Geometry\n"
        << "  set Inner radius   = " << cell.R_i << "\n"
        << "  set Outer radius   = " << cell.R_o << "\n"
        << "  set Split radius   = " << cell.R_s << "\n"
        << "  set Filling height = " << cell.H << "\n"
        << "end\n"
        << "subsection Operating conditions\n"
        << "  set Rotation frequency = " << cell.rotation_frequency << "\n"
        << "end\n"
        << "subsection Rheology\n"
        << "  subsection Material\n"
        << "    set Particle diameter = " << cell.mean_diameter << "\n"
        << "    set Particle density  = " << cell.particle_density << "\n"
        << "    set Gravity           = " << cell.gravity << "\n"
        << "  end\n"
        << "  subsection Volume fraction\n"
        << "    set Constant volume fraction = " << cell.volume_fraction << "\n"
        << "  end\n"
        << "end\n";
  prm << "subsection Output\n"
      << "  set Shear band heights = " << par.continuum_band_heights << "\n"
      << "  set Write fields       = false\n"
      << "  set Write HDF5         = false\n"
      << "  set Quiet              = true\n"
      << "end\n";
  out.continuum_file = (dir / "continuum.prm").string();
  RunDirectory(dir.string()).write("continuum.prm", prm.str());

  const std::string executable = par.executable.empty() ? "/proc/self/exe" : par.executable;
  const auto        t0         = std::chrono::steady_clock::now();
  std::size_t       k          = 0;
  WidthModel        model      = [&](const double A) -> WidthEvaluation
  {
    std::ostringstream name;
    name << "solve_" << std::setw(2) << std::setfill('0') << k++;
    const fs::path case_dir = dir / name.str();
    fs::create_directories(case_dir);
    std::vector<std::string> overrides = par.continuum_overrides;
    overrides.push_back("Rheology/Nonlocal/A=" + number_string(A, 10));
    overrides.push_back("Output/Directory=" + case_dir.string());
    const auto        t    = std::chrono::steady_clock::now();
    const std::string log  = (case_dir / "solve.log").string();
    const int         code = run_solve(executable, out.continuum_file, overrides, log);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    if (code == 2)
      throw InputError("Nonlocal fit: granflow solve rejected the continuum parameters ('" +
                       par.continuum_parameter_file + "' with the DEM cell, see " + log +
                       "):" + log_tail(log));
    if (code != 0)
      throw ComputationError("Nonlocal fit: granflow solve at A = " + number_string(A, 10) +
                             " failed (exit code " + std::to_string(code) + ", see " + log +
                             "):" + log_tail(log));
    const auto      band = compare::BandTable::read((case_dir / "shear_band.csv").string());
    WidthEvaluation e;
    e.A         = A;
    e.directory = case_dir.string();
    for (std::size_t i = 0; i < out.data.z.size(); ++i)
    {
      const double W = band.W_at(out.data.z[i]);
      if (!std::isfinite(W))
        throw ComputationError("Nonlocal fit: the continuum run at A = " + number_string(A, 10) +
                               " has no band width at z = " + number_string(out.data.z[i], 10) +
                               " m (its shear_band.csv spans " + number_string(band.z_min(), 10) +
                               " to " + number_string(band.z_max(), 10) +
                               " m); raise 'Nonlocal fit/z min'.");
      e.W_solver.push_back(W);
      // Gaussian kernel of standard deviation w: an erf band of width W looks sqrt(W^2 + 2 w^2)
      // wide (the erf is the normal CDF with standard deviation W/sqrt(2)).
      e.W.push_back(std::sqrt(W * W + 2.0 * w * w));
    }
    std::cout << "calibrate: nonlocal fit: solve " << k << " at A = " << std::setprecision(6) << A
              << ": W_NGF(z_top) = " << e.W.back() << " m (DEM " << out.data.W.back()
              << "), chi^2 = " << chi_square(out.data, e.W) << ", " << std::setprecision(3) << dt
              << " s" << std::endl;
    return e;
  };
  out.fit       = fit_cooperativity_amplitude(out.data, model, par);
  out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The Nonlocal entries the best solve used (its parameters.prm, complete with defaults).
  dealii::ParameterHandler rheology_prm;
  rheology::RheologyParameters::declare_parameters(rheology_prm);
  const std::string used = out.fit.best.directory + "/parameters.prm";
  try
  {
    rheology_prm.parse_input(used, "", /*skip_undefined=*/true);
  }
  catch (const std::exception &e)
  {
    throw ComputationError("Nonlocal fit: cannot read the Rheology section of '" + used +
                           "': " + e.what());
  }
  rheology_prm.enter_subsection("Rheology");
  rheology_prm.enter_subsection("Nonlocal");
  out.block.local_law = rheology_prm.get("Local law");
  out.block.mu_s      = rheology_prm.get_double("mu_s");
  out.block.mu_2      = rheology_prm.get_double("mu_2");
  out.block.I_0       = rheology_prm.get_double("I_0");
  rheology_prm.leave_subsection();
  rheology_prm.leave_subsection();
  out.block.A = out.fit.A;
  return out;
}



std::string nonlocal_width_fit_csv(const NonlocalWidthFitOutput &o)
{
  std::ostringstream s;
  s << "# units: z, W_DEM, sigma_W, W_NGF, W_NGF_solver [m]; normalized_residual [-]\n"
    << "# DEM band widths and the NGF continuum at the fitted A = " << std::setprecision(6)
    << o.fit.A << " (W_NGF includes the kernel correction; W_NGF_solver is the solver's own)\n"
    << "z,W_DEM,sigma_W,W_NGF,W_NGF_solver,normalized_residual\n"
    << std::setprecision(10);
  for (std::size_t i = 0; i < o.data.z.size(); ++i)
    s << o.data.z[i] << ',' << o.data.W[i] << ',' << o.data.sigma[i] << ',' << o.fit.best.W[i]
      << ',' << o.fit.best.W_solver[i] << ',' << (o.fit.best.W[i] - o.data.W[i]) / o.data.sigma[i]
      << '\n';
  return s.str();
}



std::string nonlocal_rheology_block(const NonlocalWidthFitOutput &o)
{
  std::ostringstream s, c;
  c << std::setprecision(3) << "+- " << o.fit.A_error << " (" << o.fit.n_points
    << " DEM band heights, chi^2/(n-1) = " << o.fit.reduced_chi2 << ", rms " << o.fit.rms * 1e3
    << " mm, " << o.fit.n_solves << " solves, " << o.fit.status << ")";
  s << std::setprecision(10)
    << "  # Nonlocal granular fluidity (set Model = nonlocal to use it): A fitted to the DEM\n"
    << "  # band widths W(z) with this local law, mu_s, mu_2, I_0 (those of the fit's solves)\n"
    << "  subsection Nonlocal\n"
    << "    set Local law = " << o.block.local_law << "\n"
    << "    set mu_s      = " << o.block.mu_s << "\n"
    << "    set mu_2      = " << o.block.mu_2 << "\n"
    << "    set I_0       = " << o.block.I_0 << "\n"
    << "    # A: " << c.str() << "\n"
    << "    set A         = " << o.fit.A << "\n"
    << "  end\n";
  return s.str();
}



nlohmann::json nonlocal_fit_json(const NonlocalWidthFitOutput &o, const NonlocalFitParameters &p)
{
  nlohmann::json j;
  j["A"]                        = finite_or_null(o.fit.A);
  j["standard_error"]           = finite_or_null(o.fit.A_error);
  j["standard_error_unscaled"]  = finite_or_null(o.fit.A_error_unscaled);
  j["chi2"]                     = finite_or_null(o.fit.chi2);
  j["reduced_chi2"]             = finite_or_null(o.fit.reduced_chi2);
  j["rms_m"]                    = finite_or_null(o.fit.rms);
  j["n_points"]                 = o.fit.n_points;
  j["n_solves"]                 = o.fit.n_solves;
  j["brent_iterations"]         = o.fit.brent_iterations;
  j["converged"]                = o.fit.converged;
  j["at_bound"]                 = o.fit.at_bound;
  j["status"]                   = o.fit.status;
  j["wall_time_s"]              = o.wall_time;
  j["initial_A"]                = p.initial_A;
  j["A_bounds"]                 = {p.A_min, p.A_max};
  j["tolerance"]                = p.tolerance;
  j["continuum_parameter_file"] = p.continuum_parameter_file;
  j["continuum_file"]           = o.continuum_file;
  j["cell_from_dem"]            = p.cell_from_dem;
  j["kernel_correction"]        = p.kernel_correction;
  j["local_law"]                = o.block.local_law;
  j["mu_s"]                     = o.block.mu_s;
  j["mu_2"]                     = o.block.mu_2;
  j["I_0"]                      = o.block.I_0;
  j["best_solve"]               = o.fit.best.directory;
  for (const auto &e : o.fit.history)
    j["evaluations"].push_back({{"A", e.A}, {"chi2", finite_or_null(e.chi2)}});
  return j;
}
} // namespace granflow::calibration
