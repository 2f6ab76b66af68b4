#include "solver/run_output.h"

#include "rheology/material.h"
#include "solver/backend.h"
#include "solver/linear_algebra.h"

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace granflow::solver
{
using namespace dealii;

LithostaticPressure::LithostaticPressure(const rheology::Material &material,
                                         const double              H,
                                         const double              phi,
                                         const Representation      representation,
                                         const unsigned int        n)
    : H(H)
    , rho_g(material.particle_density * material.gravity)
    , representation(representation)
    , phi(n + 1, phi)
{
  integrate();
}



double LithostaticPressure::operator()(const double z) const
{
  if (representation == Representation::exact)
    return rho_g * phi.front() * std::max(H - z, 0.0);
  const unsigned int n = phi.size() - 1;
  const double       s = std::clamp(z / H * n, 0.0, static_cast<double>(n));
  const auto         k = std::min(static_cast<unsigned int>(s), n - 1);
  return p[k] + (s - k) * (p[k + 1] - p[k]);
}



void LithostaticPressure::set_volume_fraction(const std::vector<double> &new_phi)
{
  AssertThrow(representation == Representation::tabulated && new_phi.size() == phi.size(),
              ExcMessage("LithostaticPressure: a volume-fraction table needs the tabulated "
                         "representation with n + 1 values."));
  phi = new_phi;
  integrate();
}



void LithostaticPressure::integrate()
{
  const unsigned int n = phi.size() - 1;
  p.assign(n + 1, 0.0);
  for (unsigned int k = n; k-- > 0;)
    p[k] = p[k + 1] + rho_g * 0.5 * (phi[k] + phi[k + 1]) * H / n;
}



std::string convergence_csv(const SolveStatistics &stats)
{
  std::ostringstream out;
  out << "# units: stage, iteration [-]; strain_rate_floor [1/s]; kind [-] (newtonian, picard, "
         "newton, converged or converged_step); residual [-] (residual ratio before the step); "
         "step_length [-]; "
         "linear_iterations [-]; time_s [s] (wall time since the start of the solve)\n"
      << "stage,strain_rate_floor,iteration,kind,residual,step_length,linear_iterations,time_s\n"
      << std::setprecision(8);
  for (const auto &r : stats.history)
    out << r.stage << ',' << r.strain_rate_floor << ',' << r.iteration << ',' << r.kind << ','
        << r.residual << ',' << r.step_length << ',' << r.linear_iterations << ',' << r.time
        << '\n';
  return out.str();
}



void remove_old_results(const RunDirectory &dir, const MPI_Comm comm)
{
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    for (const auto &entry : std::filesystem::directory_iterator(dir.path()))
    {
      const std::string name = entry.path().filename().string();
      if (name == "summary.json" || name == "shear_band.csv" || name == "convergence.csv" ||
          name == "omega_profiles.csv" || name == "omega_field.csv" ||
          name == "failed_convergence.csv" || name == "band.png" || name.rfind("solution", 0) == 0)
        std::filesystem::remove(entry.path());
    }
  MPI_Barrier(comm);
}



void record_failed_run(const RunDirectory &output,
                       const RunDirectory &staging,
                       const std::string  &history_csv,
                       const MPI_Comm      comm)
{
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    staging.write("failed_convergence.csv", history_csv);
  commit_staged_results(output, staging, comm);
}



void write_field_files(DataOut<2>         &data_out,
                       const RunDirectory &dir,
                       const bool          hdf5,
                       const MPI_Comm      comm,
                       const std::string  &name)
{
  const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  std::ostringstream piece;
  data_out.write_vtu(piece);
  dir.write(name + "." + std::to_string(rank) + ".vtu", piece.str());
  if (rank == 0)
  {
    std::vector<std::string> names;
    for (unsigned int i = 0; i < n_ranks; ++i)
      names.push_back(name + "." + std::to_string(i) + ".vtu");
    std::ostringstream record;
    data_out.write_pvtu_record(record, names);
    dir.write(name + ".pvtu", record.str());
  }
  if (hdf5)
  {
    DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
    data_out.write_filtered_data(filter);
    data_out.write_hdf5_parallel(filter, dir.file(name + ".h5"), comm);
    const std::vector<XDMFEntry> entries{
        data_out.create_xdmf_entry(filter, name + ".h5", 0.0, comm)};
    data_out.write_xdmf_file(entries, dir.file(name + ".xdmf"), comm);
  }
}



LocalRheologyFields::LocalRheologyFields(const rheology::ShearViscosity     &viscosity,
                                         const rheology::RheologyParameters &rheology,
                                         std::function<double(double)>       pressure,
                                         std::string                         velocity_name,
                                         VelocityMeasure                     velocity,
                                         StrainRate                          strain_rate)
    : viscosity(viscosity)
    , rheology(rheology)
    , pressure(std::move(pressure))
    , velocity_name(std::move(velocity_name))
    , velocity(std::move(velocity))
    , strain_rate(std::move(strain_rate))
{
}



std::vector<std::string> LocalRheologyFields::get_names() const
{
  return {velocity_name,
          "gdot",
          "p",
          "mu",
          "mu_I",
          "f_q",
          "f_p",
          "f_g",
          "f_c",
          "eta_s",
          "I",
          "p_star",
          "pg_star",
          "Bo",
          "phi"};
}



std::vector<DataComponentInterpretation::DataComponentInterpretation>
LocalRheologyFields::get_data_component_interpretation() const
{
  return std::vector<DataComponentInterpretation::DataComponentInterpretation>(
      get_names().size(), DataComponentInterpretation::component_is_scalar);
}



UpdateFlags LocalRheologyFields::get_needed_update_flags() const
{
  return update_values | update_gradients | update_quadrature_points;
}



void LocalRheologyFields::evaluate_scalar_field(const DataPostprocessorInputs::Scalar<2> &in,
                                                std::vector<Vector<double>>              &out) const
{
  for (unsigned int q = 0; q < in.solution_values.size(); ++q)
  {
    const Point<2>           &x    = in.evaluation_points[q];
    const double              u    = in.solution_values[q];
    const double              gdot = strain_rate(x, u, in.solution_gradients[q]);
    const double              p    = std::max(pressure(x[1]), 0.0);
    const auto                v    = viscosity.evaluate(gdot, p);
    const auto               &fr   = v.friction;
    const std::vector<double> values{velocity(x, u, in.solution_gradients[q]),
                                     gdot,
                                     p,
                                     fr.mu,
                                     fr.mu_I,
                                     fr.f_q,
                                     fr.f_p,
                                     fr.f_g,
                                     fr.f_c,
                                     v.eta,
                                     v.numbers.I,
                                     v.numbers.p_star,
                                     v.numbers.pg_star,
                                     v.numbers.Bo,
                                     rheology.volume_fraction(v.numbers)};
    AssertDimension(values.size(), out[q].size());
    for (unsigned int c = 0; c < values.size(); ++c)
      out[q](c) = values[c];
  }
}



void add_timings(nlohmann::json &j, const TimerOutput &timings)
{
  const auto totals = timings.get_summary_data(TimerOutput::total_wall_time);
  auto       total  = [&](const std::string &section)
  {
    const auto it = totals.find(section);
    return it == totals.end() ? 0.0 : it->second;
  };
  j["timings_s"] = {{"assembly", total("assembly")},
                    {"linear_solve", total("linear solve")},
                    {"output", total("output")}};
}



const char *linear_algebra_name()
{
#ifdef GRANFLOW_LA_PETSC
  return "PETSc";
#else
  return "Trilinos";
#endif
}



void add_linear_algebra(nlohmann::json &j, const std::string &linear_solver)
{
  j["linear_algebra"] = linear_algebra_name();
  j["linear_solver"]  = linear_solver;
}
} // namespace granflow::solver
