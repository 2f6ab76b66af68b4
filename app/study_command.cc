// `granflow study FILE.prm`: from DEM runs to held-out predictions in one command. Every step is
// an existing granflow command run as a child process (as `granflow sweep` drives `granflow
// solve`), reading and writing files only, so each step can also be re-run alone:
//   dem/<name>/  granflow dem     (every row of the runs table; `Parallel runs` at once)
//   cg/<name>/   granflow cg      (its snapshots from the row's `cg start time`)
//   calibrate/   granflow calibrate on the fit runs (with the nonlocal model: the A fit too)
//   band/<name>/ granflow calibrate with the held-out run as band run only (its DEM band)
//   predict/<name>/<model>/ granflow solve in the held-out run's cell, calibrated rheology
//   compare/<name>/<model>/ granflow compare (band, and torque from the DEM run's torque.csv)
// study.json (rewritten after every step) gathers status, timings, coefficients and the
// held-out comparison against the targets of the calibrated prediction; study.png sums it up.
#include "app/commands.h"

#include "core/build_info.h"
#include "core/child_process.h"
#include "core/csv_table.h"
#include "core/input_error.h"
#include "core/input_paths.h"
#include "core/parameter_helpers.h"
#include "core/progress.h"
#include "core/run_directory.h"
#include "dem_calibration/dem/simulation.h"

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

namespace granflow::app
{
namespace
{
namespace fs = std::filesystem;
using dealii::Patterns::Anything;
using dealii::Patterns::Bool;
using dealii::Patterns::FileName;
using dealii::Patterns::Integer;
using dealii::Patterns::MultipleSelection;

const double nan = std::numeric_limits<double>::quiet_NaN();

enum class Model
{
  local,
  nonlocal
};
const std::vector<std::pair<std::string, Model>> model_names = {{"local", Model::local},
                                                                {"nonlocal", Model::nonlocal}};

enum class Role
{
  fit,
  heldout
};
const std::vector<std::pair<std::string, Role>> role_names = {{"fit", Role::fit},
                                                              {"heldout", Role::heldout}};

// Issue targets of the calibrated prediction on every held-out run.
constexpr double target_dR_c_diameters   = 1.0;       // |dR_c| <= 1 d at 0.1 H .. 0.9 H
constexpr double target_width_error      = 0.20;      // mean |W_c - W_DEM| / W_DEM
constexpr double target_torque_deviation = 0.10;      // | |T_c| / |T_DEM| - 1 |
constexpr double window_low = 0.1, window_high = 0.9; // height window, fractions of H



/** @brief `granflow study` parameters: the study, its base files and per-step overrides. */
struct StudyParameters
{
  std::string              output_directory = "output/study";
  std::string              runs_table;
  std::vector<Model>       models        = {Model::local};
  unsigned int             parallel_runs = 1;
  std::string              python        = "/usr/bin/python3";
  bool                     plot          = true;
  std::string              nonlocal_band_run;
  std::string              dem_directory; ///< empty: <output_directory>/dem
  std::vector<std::string> excluded_runs;
  std::string dem_file, cg_file, calibration_file, local_solve_file, nonlocal_solve_file;
  std::vector<std::string> dem_overrides, cg_overrides, calibration_overrides,
      local_solve_overrides, nonlocal_solve_overrides;

  static void declare_parameters(dealii::ParameterHandler &prm);
  void        parse_parameters(dealii::ParameterHandler &prm);

  bool has(const Model m) const
  {
    return std::find(models.begin(), models.end(), m) != models.end();
  }
};



const std::vector<std::pair<std::string, std::string StudyParameters::*>> base_files = {
    {"DEM", &StudyParameters::dem_file},
    {"Coarse graining", &StudyParameters::cg_file},
    {"Calibration", &StudyParameters::calibration_file},
    {"Local solve", &StudyParameters::local_solve_file},
    {"Nonlocal solve", &StudyParameters::nonlocal_solve_file}};
const std::vector<std::pair<std::string, std::vector<std::string> StudyParameters::*>>
    override_lists = {{"DEM", &StudyParameters::dem_overrides},
                      {"Coarse graining", &StudyParameters::cg_overrides},
                      {"Calibration", &StudyParameters::calibration_overrides},
                      {"Local solve", &StudyParameters::local_solve_overrides},
                      {"Nonlocal solve", &StudyParameters::nonlocal_solve_overrides}};



std::string trim(const std::string &s)
{
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}



// "a=1; b/c=2" -> {"a=1", "b/c=2"} (each an assignment for --set)
std::vector<std::string> split_assignments(const std::string &entry, const std::string &list)
{
  std::vector<std::string> items;
  std::stringstream        in(list);
  for (std::string item; std::getline(in, item, ';');)
  {
    item = trim(item);
    if (item.empty())
      continue;
    if (item.find('=') == std::string::npos)
      throw InputError("Parameter '" + entry + "': '" + item +
                       "' is not an assignment 'Section/Name=value' (items are separated by ';').");
    items.push_back(item);
  }
  return items;
}



void StudyParameters::declare_parameters(dealii::ParameterHandler &prm)
{
  const StudyParameters d;
  prm.enter_subsection("Study");
  {
    prm.declare_entry("Output directory",
                      d.output_directory,
                      FileName(),
                      "Folder of the study (relative to the working directory): dem/<name>/, "
                      "cg/<name>/, calibrate/, band/<name>/, predict/<name>/<model>/, "
                      "compare/<name>/<model>/, study.json, study.png.");
    prm.declare_entry("Runs table",
                      "",
                      Anything(),
                      "CSV of the DEM runs (relative to this file): columns name (letters, "
                      "digits, '.', '-', '_'), role (fit | heldout), cg start time (shear time "
                      "[s] from which granflow cg averages), and any number of columns whose "
                      "header is a DEM parameter below DEM/ (e.g. 'Geometry/Rotation "
                      "frequency', Seed, 'Geometry/Fill height', 'End time'), set on the DEM base "
                      "file for that run; an empty field keeps the base file's value.");
    prm.declare_entry("DEM directory",
                      "",
                      FileName(),
                      "Folder of the DEM runs, dem/<name>/ of the runs (relative to the working "
                      "directory); empty: <Output directory>/dem. Studies that share it share "
                      "their finished DEM runs (e.g. a second calibration on a subset of them).");
    prm.declare_entry("Exclude runs",
                      "",
                      Anything(),
                      "Comma-separated names of runs of the runs table that this study leaves "
                      "out (not simulated, not fitted, not predicted); each must be a name of the "
                      "table.");
    prm.declare_entry("Models",
                      "local",
                      MultipleSelection("local|nonlocal"),
                      "Continuum models predicted on the held-out runs: local (the calibrated "
                      "generalized law, Eq. 2.22) and/or nonlocal (NGF with the amplitude A "
                      "fitted to the DEM widths by calibrate's Nonlocal fit).");
    prm.declare_entry("Parallel runs",
                      number_string(d.parallel_runs),
                      Integer(1, 64),
                      "DEM runs (each followed by its coarse graining) running at once, as "
                      "separate processes; each uses the DEM file's Threads.");
    prm.declare_entry("Plot",
                      "true",
                      Bool(),
                      "Draw study.png (and the plots of calibrate and compare); needs Python 3 "
                      "with matplotlib, skipped with a notice otherwise.");
    prm.declare_entry("Python", d.python, FileName(), "Python interpreter of the plots.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Base files");
  {
    prm.declare_entry("DEM",
                      "",
                      Anything(),
                      "granflow dem parameter file every run starts from (relative to this "
                      "file); the study sets DEM/Output directory and the runs table's values.");
    prm.declare_entry("Coarse graining",
                      "",
                      Anything(),
                      "granflow cg parameter file (grid, kernel, material); the study sets "
                      "Input/Snapshot files, Input/Start time and Output/Directory.");
    prm.declare_entry("Calibration",
                      "",
                      Anything(),
                      "granflow calibrate parameter file (selection windows, fits and, for the "
                      "nonlocal model, the Nonlocal fit subsection); the study sets Input/Dry "
                      "runs, Input/Wet runs, Input/Band run, Nonlocal fit/Enabled and Output/*.");
    prm.declare_entry("Local solve",
                      "",
                      Anything(),
                      "granflow solve parameter file of the local model (mesh, numerics); "
                      "required with Models = local. The calibrated Rheology block and the "
                      "held-out run's cell are set over it.");
    prm.declare_entry("Nonlocal solve",
                      "",
                      Anything(),
                      "granflow solve parameter file of the nonlocal model (Flow model = "
                      "nonlocal, its numerics); required with Models = nonlocal.");
  }
  prm.leave_subsection();

  prm.enter_subsection("Overrides");
  for (const auto &[name, member] : override_lists)
    prm.declare_entry(name,
                      "",
                      Anything(),
                      "Extra 'Section/Name=value' assignments (separated by ';') for every " +
                          name + " step, applied after its base file, before the study's own.");
  prm.leave_subsection();

  prm.enter_subsection("Calibration");
  prm.declare_entry("Nonlocal band run",
                    "",
                    Anything(),
                    "Name of the fit run whose DEM band widths the nonlocal amplitude A is "
                    "fitted to (and whose cell the fit's solves use); empty: the first fit run.");
  prm.leave_subsection();
}



void StudyParameters::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Study");
  output_directory = prm.get("Output directory");
  runs_table       = prm.get("Runs table");
  dem_directory    = prm.get("DEM directory");
  excluded_runs    = split_list(prm.get("Exclude runs"));
  models.clear();
  for (const auto &name : split_list(prm.get("Models")))
    models.push_back(parse_enum("Study/Models", name, model_names));
  parallel_runs = prm.get_integer("Parallel runs");
  plot          = prm.get_bool("Plot");
  python        = prm.get("Python");
  prm.leave_subsection();

  prm.enter_subsection("Base files");
  for (const auto &[name, member] : base_files)
    this->*member = prm.get(name);
  prm.leave_subsection();

  prm.enter_subsection("Overrides");
  for (const auto &[name, member] : override_lists)
    this->*member = split_assignments("Overrides/" + name, prm.get(name));
  prm.leave_subsection();

  prm.enter_subsection("Calibration");
  nonlocal_band_run = trim(prm.get("Nonlocal band run"));
  prm.leave_subsection();

  if (output_directory.empty())
    throw InputError("Parameter 'Study/Output directory' is empty.");
  if (runs_table.empty())
    throw InputError("Parameter 'Study/Runs table' is empty: give the CSV of the DEM runs.");
  if (models.empty())
    throw InputError("Parameter 'Study/Models' is empty: give local and/or nonlocal.");
  std::vector<std::pair<std::string, bool>> required = {{"DEM", true},
                                                        {"Coarse graining", true},
                                                        {"Calibration", true},
                                                        {"Local solve", has(Model::local)},
                                                        {"Nonlocal solve", has(Model::nonlocal)}};
  for (std::size_t k = 0; k < required.size(); ++k)
  {
    const std::string &file = this->*base_files[k].second;
    if (!required[k].second)
      continue;
    if (file.empty())
      throw InputError("Parameter 'Base files/" + required[k].first + "' is empty" +
                       (k >= 3 ? " but Study/Models lists that model." : "."));
    if (!fs::exists(file))
      throw InputError("Parameter 'Base files/" + required[k].first + "' = '" + file +
                       "': no such file.");
  }
  if (!fs::exists(runs_table))
    throw InputError("Parameter 'Study/Runs table' = '" + runs_table + "': no such file.");
}



/** @brief One row of the runs table. */
struct RunRow
{
  std::string                                      name;
  Role                                             role     = Role::fit;
  double                                           cg_start = 0.0;
  std::vector<std::pair<std::string, std::string>> dem_values; ///< "DEM/..." entry, value
  std::size_t                                      line = 0;
};



// Reserved columns of the runs table; every other column is a DEM parameter.
const std::set<std::string> table_columns = {"name", "role", "cg start time"};



std::vector<RunRow> read_runs_table(const std::string &path)
{
  const CsvTable table = CsvTable::read(path);
  for (const auto &column : {"name", "role", "cg start time"})
    if (!table.has_column(column))
      throw InputError("Runs table '" + path + "' has no column '" + column +
                       "' (needed: name, role, cg start time, then DEM parameter columns).");
  std::vector<RunRow>   rows;
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.n_rows(); ++i)
  {
    RunRow     row;
    const auto where = "Runs table '" + path + "', line " + std::to_string(table.line_number(i));
    row.line         = table.line_number(i);
    row.name         = table.text_column("name")[i];
    if (row.name.empty() ||
        row.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                   "0123456789._-") != std::string::npos ||
        row.name == "." || row.name == "..")
      throw InputError(where + ": name '" + row.name +
                       "' must be letters, digits, '.', '-' or '_' (it names the run's folders).");
    if (!names.insert(row.name).second)
      throw InputError(where + ": the name '" + row.name + "' is used twice.");
    const std::string role = table.text_column("role")[i];
    if (role == "fit_wet")
      throw InputError(where + ": role 'fit_wet' (wet calibration runs) is not supported by "
                               "granflow study yet; allowed: fit | heldout.");
    if (role != "fit" && role != "heldout")
      throw InputError(where + ": role '" + role + "' is not one of fit | heldout.");
    row.role = role == "fit" ? Role::fit : Role::heldout;
    if (!parse_finite_number(table.text_column("cg start time")[i], row.cg_start) ||
        row.cg_start < 0.0)
      throw InputError(where + ": cg start time '" + table.text_column("cg start time")[i] +
                       "' must be a number >= 0 (shear time in s).");
    for (const auto &column : table.columns())
      if (table_columns.count(column) == 0)
      {
        const std::string value = table.text_column(column)[i];
        if (column == "Output directory")
          throw InputError("Runs table '" + path +
                           "': the column 'Output directory' is set by the study "
                           "(<Output directory>/dem/<name>); remove it.");
        if (!value.empty())
          row.dem_values.emplace_back("DEM/" + column, value);
      }
    rows.push_back(std::move(row));
  }
  if (rows.empty())
    throw InputError("Runs table '" + path + "' has no runs.");
  return rows;
}



// Value of "Section/Sub/Name" in prm.
std::string get_entry(dealii::ParameterHandler &prm, const std::string &entry)
{
  std::vector<std::string> parts;
  std::stringstream        in(entry);
  for (std::string part; std::getline(in, part, '/');)
    parts.push_back(part);
  for (std::size_t k = 0; k + 1 < parts.size(); ++k)
    prm.enter_subsection(parts[k]);
  std::string value;
  try
  {
    value = prm.get(parts.back());
  }
  catch (...)
  {
    for (std::size_t k = 0; k + 1 < parts.size(); ++k)
      prm.leave_subsection();
    throw;
  }
  for (std::size_t k = 0; k + 1 < parts.size(); ++k)
    prm.leave_subsection();
  return value;
}



bool same_value(const std::string &a, const std::string &b)
{
  double x = 0, y = 0;
  if (parse_finite_number(a, x) && parse_finite_number(b, y))
    return std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
  return trim(a) == trim(b);
}



std::string join(const std::vector<std::string> &items, const std::string &separator)
{
  std::string s;
  for (const auto &item : items)
    s += (s.empty() ? "" : separator) + item;
  return s;
}



std::string absolute(const std::string &path)
{
  return fs::absolute(path).lexically_normal().string();
}



// mtime, or the oldest possible time for a missing file
fs::file_time_type modified(const std::string &path)
{
  std::error_code ec;
  const auto      t = fs::last_write_time(path, ec);
  return ec ? fs::file_time_type::min() : t;
}



nlohmann::json finite_or_null(const double x)
{
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}



nlohmann::json read_json(const std::string &path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open '" + path + "'.");
  try
  {
    return nlohmann::json::parse(in);
  }
  catch (const std::exception &e)
  {
    throw InputError("'" + path + "' is not valid JSON: " + e.what());
  }
}



/** @brief One child process of the study: what it ran, and how it ended. */
struct Step
{
  std::string              key;    ///< e.g. "cg/r1_s1", "predict/heldout_H40/local"
  std::string              status; ///< pending | done | reused | failed | not run
  int                      exit_code = -1;
  double                   wall_time = 0.0;
  std::string              directory, log, note;
  std::vector<std::string> command;

  nlohmann::json to_json() const
  {
    nlohmann::json j = {{"status", status},
                        {"directory", directory},
                        {"log", log},
                        {"command", command},
                        {"wall_time_s", wall_time}};
    j["exit_code"]   = exit_code >= 0 ? nlohmann::json(exit_code) : nlohmann::json(nullptr);
    if (!note.empty())
      j["note"] = note;
    return j;
  }
};



class Study
{
public:
  Study(const StudyParameters &parameters, const std::vector<RunRow> &rows, std::string file)
      : p(parameters)
      , rows(rows)
      , parameter_file(std::move(file))
      , out(parameters.output_directory)
      , start(std::chrono::steady_clock::now())
  {
    const std::string previous_file = out.file("study.json");
    if (fs::exists(previous_file))
      try
      {
        previous = read_json(previous_file);
      }
      catch (const std::exception &)
      {
        previous = nlohmann::json(); // unreadable: nothing is reused but the DEM runs
      }
  }

  void check_dem_parameters() const;
  void check_finished_dem_runs() const;
  void run();

private:
  std::string dir(const std::string &step) const { return out.file(step); }
  std::string dem_dir(const RunRow &r) const
  {
    return p.dem_directory.empty() ? dir("dem/" + r.name) : p.dem_directory + "/" + r.name;
  }
  std::string              cg_dir(const RunRow &r) const { return dir("cg/" + r.name); }
  std::vector<std::string> dem_command(const RunRow &r) const;
  std::vector<std::string> cg_command(const RunRow &r) const;
  std::vector<std::string> calibrate_command(const std::string &band_cg,
                                             bool               nonlocal,
                                             const std::string &output,
                                             bool               plot) const;
  bool                     reusable(const Step                     &step,
                                    const std::string              &marker,
                                    const std::vector<std::string> &inputs) const;
  Step &new_step(const std::string &key, const std::string &directory, const std::string &log);
  void  finish_step(Step &step, int code, double seconds);
  void  run_step(Step &step, const std::string &marker, const std::vector<std::string> &inputs);
  void  run_dem_and_cg();
  void  run_calibration();
  void  run_heldout(const RunRow &r);
  void  predict(const RunRow &r, Model m);
  void  evaluate(const RunRow &r, Model m);
  void  write_json(const std::string &status);
  void  plot() const;

  StudyParameters                       p;
  std::vector<RunRow>                   rows;
  std::string                           parameter_file;
  RunDirectory                          out;
  std::chrono::steady_clock::time_point start;
  nlohmann::json                        previous;
  std::vector<std::string>              order; ///< step keys in the order they were made
  std::map<std::string, Step>           steps;
  nlohmann::json                        results    = nlohmann::json::object();
  const std::string                     executable = "/proc/self/exe";
};



std::vector<std::string> Study::dem_command(const RunRow &r) const
{
  std::vector<std::string> c = {executable, "dem", p.dem_file};
  for (const auto &o : p.dem_overrides)
    c.insert(c.end(), {"--set", o});
  c.insert(c.end(), {"--set", "DEM/Output directory=" + dem_dir(r)});
  for (const auto &[entry, value] : r.dem_values)
    c.insert(c.end(), {"--set", entry + "=" + value});
  return c;
}



std::vector<std::string> Study::cg_command(const RunRow &r) const
{
  std::vector<std::string> c = {executable, "cg", p.cg_file};
  for (const auto &o : p.cg_overrides)
    c.insert(c.end(), {"--set", o});
  std::ostringstream start_time;
  start_time << std::setprecision(12) << r.cg_start;
  c.insert(c.end(),
           {"--set",
            "Input/Format=granflow",
            "--set",
            "Input/Snapshot files=" + absolute(dem_dir(r)) + "/snapshots/snapshot_*.h5",
            "--set",
            "Input/Start time=" + start_time.str(),
            "--set",
            "Output/Directory=" + cg_dir(r)});
  return c;
}



std::vector<std::string> Study::calibrate_command(const std::string &band_cg,
                                                  const bool         nonlocal,
                                                  const std::string &output,
                                                  const bool         plot) const
{
  std::vector<std::string> fit_runs;
  for (const auto &r : rows)
    if (r.role == Role::fit)
      fit_runs.push_back(absolute(cg_dir(r)));
  std::vector<std::string> c = {executable, "calibrate", p.calibration_file};
  for (const auto &o : p.calibration_overrides)
    c.insert(c.end(), {"--set", o});
  c.insert(c.end(),
           {"--set",
            "Input/Dry runs=" + join(fit_runs, ", "),
            "--set",
            "Input/Wet runs=",
            "--set",
            "Input/Band run=" + absolute(band_cg),
            "--set",
            std::string("Nonlocal fit/Enabled=") + (nonlocal ? "true" : "false"),
            "--set",
            "Output/Directory=" + output,
            "--set",
            std::string("Output/Plot=") + (plot ? "true" : "false"),
            "--set",
            "Output/Python=" + p.python});
  return c;
}



void Study::check_dem_parameters() const
{
  // Every run's DEM parameters parse (entry names, ranges, cross-checks) before the first run.
  for (const auto &r : rows)
  {
    ParameterInput input;
    input.parameter_file = p.dem_file;
    input.overrides      = p.dem_overrides;
    for (const auto &[entry, value] : r.dem_values)
      input.overrides.push_back(entry + "=" + value);
    try
    {
      dealii::ParameterHandler prm;
      dem::DemParameters::declare_parameters(prm);
      read_parameters(prm, input);
      dem::DemParameters parameters;
      parameters.parse_parameters(prm);
    }
    catch (const InputError &e)
    {
      throw InputError("Runs table '" + p.runs_table + "', line " + std::to_string(r.line) +
                       " (run '" + r.name + "'): " + e.what());
    }
  }
}



void Study::check_finished_dem_runs() const
{
  for (const auto &r : rows)
  {
    const std::string d = dem_dir(r);
    if (!fs::exists(d + "/summary.json"))
      continue;
    dealii::ParameterHandler prm;
    dem::DemParameters::declare_parameters(prm);
    try
    {
      prm.parse_input(d + "/parameters.prm", "", /*skip_undefined=*/true);
    }
    catch (const std::exception &e)
    {
      throw InputError("run '" + r.name + "': the finished DEM run '" + d +
                       "' has no readable parameters.prm (" + e.what() +
                       "); remove the directory to re-run it.");
    }
    std::vector<std::pair<std::string, std::string>> requested;
    for (const auto &o : p.dem_overrides)
    {
      const auto eq = o.find('=');
      requested.emplace_back(trim(o.substr(0, eq)), trim(o.substr(eq + 1)));
    }
    requested.insert(requested.end(), r.dem_values.begin(), r.dem_values.end());
    for (const auto &[entry, value] : requested)
    {
      if (entry == "DEM/Output directory")
        continue;
      std::string made;
      try
      {
        made = get_entry(prm, entry);
      }
      catch (const std::exception &)
      {
        throw InputError("run '" + r.name + "': the finished DEM run '" + d + "' has no entry '" +
                         entry + "' in its parameters.prm.");
      }
      if (!same_value(made, value))
        throw InputError("run '" + r.name + "': the finished DEM run '" + d + "' was made with '" +
                         entry + "' = " + made + ", but the study asks for " + value +
                         " (runs table '" + p.runs_table + "', line " + std::to_string(r.line) +
                         "); fix the table, or remove that directory to re-run it.");
    }
  }
}



bool Study::reusable(const Step                     &step,
                     const std::string              &marker,
                     const std::vector<std::string> &inputs) const
{
  // Rule: the step's marker file exists and is newer than each input file, and the previous
  // study.json ran this step with the same command and it succeeded.
  if (!fs::exists(marker))
    return false;
  const auto t = modified(marker);
  for (const auto &input : inputs)
    if (!fs::exists(input) || !(modified(input) < t))
      return false;
  if (!previous.contains("steps") || !previous["steps"].contains(step.key))
    return false;
  const auto &before = previous["steps"][step.key];
  const auto  status = before.value("status", "");
  return (status == "done" || status == "reused") &&
         before.value("command", nlohmann::json()) == nlohmann::json(step.command);
}



Step &Study::new_step(const std::string &key, const std::string &directory, const std::string &log)
{
  Step s;
  s.key       = key;
  s.status    = "pending";
  s.directory = directory;
  s.log       = log;
  order.push_back(key);
  return steps[key] = s;
}



void Study::finish_step(Step &step, const int code, const double seconds)
{
  step.exit_code = code;
  step.wall_time = seconds;
  step.status    = code == 0 ? "done" : "failed";
  std::cout << "study: " << step.key << ": "
            << (code == 0 ? "done"
                          : "FAILED (exit code " + std::to_string(code) + ", see " + step.log + ")")
            << " in " << format_duration(seconds) << " | elapsed "
            << format_duration(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
            << std::endl;
  write_json("running");
}



void Study::run_step(Step &step, const std::string &marker, const std::vector<std::string> &inputs)
{
  if (reusable(step, marker, inputs))
  {
    step.status    = "reused";
    step.note      = "outputs newer than the inputs, same command as before";
    step.wall_time = previous["steps"][step.key].value("wall_time_s", 0.0); // when it ran
    std::cout << "study: " << step.key << ": reused (finished before)" << std::endl;
    write_json("running");
    return;
  }
  fs::create_directories(step.directory);
  std::cout << "study: " << step.key << " ..." << std::endl;
  const auto t0   = std::chrono::steady_clock::now();
  const int  code = run_process("study", step.command, step.log);
  finish_step(
      step, code, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}



void Study::run_dem_and_cg()
{
  // One job per row: granflow dem (unless finished), then granflow cg; at most
  // `Parallel runs` child processes at once.
  struct Job
  {
    const RunRow                         *row;
    int                                   stage = 0; // 0: dem, 1: cg, 2: finished
    int                                   pid   = -1;
    std::chrono::steady_clock::time_point started;
  };
  std::vector<Job> jobs;
  for (const auto &r : rows)
  {
    Step &dem   = new_step("dem/" + r.name, dem_dir(r), dem_dir(r) + "/dem.log");
    dem.command = dem_command(r);
    Step &cg    = new_step("cg/" + r.name, cg_dir(r), cg_dir(r) + "/cg.log");
    cg.command  = cg_command(r);
    jobs.push_back(Job{&r, 0, -1, {}});
  }
  write_json("running");

  // Start the next process of a job (or mark the job finished); returns true if one started.
  const auto advance = [&](Job &job) -> bool
  {
    while (job.stage < 2)
    {
      const RunRow &r    = *job.row;
      Step         &dem  = steps["dem/" + r.name];
      Step         &cg   = steps["cg/" + r.name];
      Step         &step = job.stage == 0 ? dem : cg;
      if (job.stage == 0 && fs::exists(dem_dir(r) + "/summary.json"))
      {
        dem.status = "reused";
        dem.note   = "summary.json present: finished run, parameters checked";
        try
        {
          // the run's own wall time (also for runs made outside the study)
          dem.wall_time = read_json(dem_dir(r) + "/summary.json").value("wall_time_s", 0.0);
        }
        catch (const std::exception &)
        {
        }
        std::cout << "study: " << dem.key << ": reused (finished run)" << std::endl;
        write_json("running");
        job.stage = 1;
        continue;
      }
      if (job.stage == 1)
      {
        if (dem.status == "failed")
        {
          cg.status = "not run";
          cg.note   = "the DEM run failed";
          job.stage = 2;
          continue;
        }
        if (reusable(cg, cg_dir(r) + "/cg_summary.json", {dem_dir(r) + "/summary.json", p.cg_file}))
        {
          cg.status    = "reused";
          cg.note      = "outputs newer than the inputs, same command as before";
          cg.wall_time = previous["steps"][cg.key].value("wall_time_s", 0.0);
          std::cout << "study: " << cg.key << ": reused (finished before)" << std::endl;
          write_json("running");
          job.stage = 2;
          continue;
        }
      }
      fs::create_directories(step.directory);
      std::cout << "study: " << step.key << " ..." << std::endl;
      job.pid     = start_process("study", step.command, step.log);
      job.started = std::chrono::steady_clock::now();
      return true;
    }
    return false;
  };

  std::size_t next = 0, running = 0;
  while (true)
  {
    while (running < p.parallel_runs && next < jobs.size())
      if (advance(jobs[next++]))
        ++running;
    if (running == 0)
      break;
    bool any = false;
    for (auto &job : jobs)
    {
      if (job.pid < 0)
        continue;
      const auto code = wait_for_process(job.pid, false);
      if (!code)
        continue;
      any     = true;
      job.pid = -1;
      --running;
      Step &step = steps[(job.stage == 0 ? "dem/" : "cg/") + job.row->name];
      finish_step(
          step,
          *code,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - job.started).count());
      ++job.stage;
      if (advance(job))
        ++running;
    }
    if (!any)
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}



void Study::run_calibration()
{
  const RunRow *band   = nullptr;
  bool          all_cg = true;
  for (const auto &r : rows)
    if (r.role == Role::fit)
    {
      if (!band && (p.nonlocal_band_run.empty() || r.name == p.nonlocal_band_run))
        band = &r;
      const auto &s = steps["cg/" + r.name].status;
      all_cg        = all_cg && (s == "done" || s == "reused");
    }
  Step &step   = new_step("calibrate", dir("calibrate"), dir("calibrate") + "/calibrate.log");
  step.command = calibrate_command(cg_dir(*band), p.has(Model::nonlocal), dir("calibrate"), p.plot);
  if (!all_cg)
  {
    step.status = "not run";
    step.note   = "a fit run's DEM run or coarse graining failed";
    write_json("running");
    return;
  }
  std::vector<std::string> inputs = {p.calibration_file};
  for (const auto &r : rows)
    if (r.role == Role::fit)
      inputs.push_back(cg_dir(r) + "/cg_summary.json");
  run_step(step, dir("calibrate") + "/calibration.json", inputs);
}



void Study::predict(const RunRow &r, const Model m)
{
  const std::string model      = enum_name(m, model_names);
  const std::string d          = dir("predict/" + r.name + "/" + model);
  Step             &step       = new_step("predict/" + r.name + "/" + model, d, d + "/solve.log");
  const std::string calibrated = dir("calibrate") + "/calibrated_rheology.prm";
  const std::string base       = m == Model::local ? p.local_solve_file : p.nonlocal_solve_file;
  const auto &overrides = m == Model::local ? p.local_solve_overrides : p.nonlocal_solve_overrides;
  step.command          = {executable, "solve", d + "/continuum.prm"};
  for (const auto &o : overrides)
    step.command.insert(step.command.end(), {"--set", o});
  step.command.insert(step.command.end(), {"--set", "Output/Directory=" + d});
  const auto &cal = steps["calibrate"].status;
  const auto &cg  = steps["cg/" + r.name].status;
  if (!(cal == "done" || cal == "reused") || !(cg == "done" || cg == "reused"))
  {
    step.status = "not run";
    step.note   = cg == "done" || cg == "reused" ? "the calibration failed"
                                                 : "the run's DEM run or coarse graining failed";
    write_json("running");
    return;
  }
  if (m == Model::nonlocal)
  {
    const auto calibration = read_json(dir("calibrate") + "/calibration.json");
    if (!calibration.contains("nonlocal_fit") || !calibration["nonlocal_fit"]["A"].is_number())
    {
      step.status = "not run";
      step.note   = "calibrate/calibration.json has no fitted nonlocal amplitude A";
      write_json("running");
      return;
    }
  }
  // The held-out run's cell (its cg_summary.json: what the DEM simulated) over the base file
  // and the calibrated rheology (fit runs only: coefficients, solid fraction, A).
  const auto         g = read_json(cg_dir(r) + "/cg_summary.json").at("geometry");
  std::ostringstream prm;
  prm << std::setprecision(12) << "# Continuum prediction of the held-out DEM run '" << r.name
      << "' by granflow study\n"
      << "# (" << model << " model): the base file, the rheology calibrated on the fit runs,\n"
      << "# then the cell of the DEM run (its cg_summary.json).\n"
      << "include " << absolute(base) << "\n"
      << "include " << absolute(calibrated) << "\n";
  if (m == Model::nonlocal)
    prm << "subsection Rheology\n  set Model = nonlocal\nend\n";
  prm << "subsection Geometry\n"
      << "  set Inner radius   = " << g.at("R_i").get<double>() << "\n"
      << "  set Outer radius   = " << g.at("R_o").get<double>() << "\n"
      << "  set Split radius   = " << g.at("R_s").get<double>() << "\n"
      << "  set Filling height = " << g.at("H").get<double>() << "\n"
      << "end\n"
      << "subsection Operating conditions\n"
      << "  set Rotation frequency = " << g.at("rotation_frequency").get<double>() << "\n"
      << "end\n"
      << "subsection Rheology\n"
      << "  subsection Material\n"
      << "    set Particle diameter = " << g.at("mean_diameter").get<double>() << "\n"
      << "    set Particle density  = " << g.at("particle_density").get<double>() << "\n"
      << "    set Gravity           = " << g.at("gravity").get<double>() << "\n"
      << "  end\n"
      << "end\n";
  // Rewritten only when it changes, so an unchanged prediction stays reusable.
  const RunDirectory folder(d);
  std::string        old;
  {
    std::ifstream      in(folder.file("continuum.prm"));
    std::ostringstream s;
    s << in.rdbuf();
    old = s.str();
  }
  if (old != prm.str())
    folder.write("continuum.prm", prm.str());
  run_step(step,
           d + "/summary.json",
           {calibrated, d + "/continuum.prm", base, cg_dir(r) + "/cg_summary.json"});
}



void Study::evaluate(const RunRow &r, const Model m)
{
  const std::string  model = enum_name(m, model_names);
  const std::string  key   = r.name + "/" + model;
  const std::string  pd = dir("predict/" + key), cd = dir("compare/" + key);
  Step              &step = new_step("compare/" + key, cd, cd + "/compare.log");
  std::ostringstream torque_start;
  torque_start << std::setprecision(12) << r.cg_start;
  step.command = {executable,
                  "compare",
                  "--continuum",
                  pd,
                  "--dem",
                  dir("band/" + r.name),
                  "--dem-run",
                  dem_dir(r),
                  "--dem-torque-start",
                  torque_start.str(),
                  "--out",
                  cd};
  if (!p.plot)
    step.command.push_back("--no-plot");
  const auto &band  = steps["band/" + r.name].status;
  const auto &solve = steps["predict/" + key].status;
  const bool  inputs_ok =
      (band == "done" || band == "reused") && (solve == "done" || solve == "reused");
  if (!inputs_ok)
  {
    step.status = "not run";
    step.note =
        solve == "done" || solve == "reused" ? "the DEM band failed" : "the prediction failed";
    write_json("running");
    return;
  }
  run_step(step,
           cd + "/comparison.json",
           {pd + "/summary.json",
            dir("band/" + r.name) + "/dem_shear_band.csv",
            dem_dir(r) + "/torque.csv"});
  if (!(step.status == "done" || step.status == "reused"))
    return;

  // The targets, from comparison.csv over 0.1 H .. 0.9 H of the held-out run.
  nlohmann::json result;
  try
  {
    const auto   cg       = read_json(cg_dir(r) + "/cg_summary.json").at("geometry");
    const double H        = cg.at("H").get<double>();
    const double d        = cg.at("mean_diameter").get<double>();
    const auto   cmp      = read_json(cd + "/comparison.json");
    const auto   csv      = CsvTable::read(cd + "/comparison.csv");
    const auto   z        = csv.column("z");
    const auto   dR_c     = csv.column("dR_c");
    const auto   rel      = csv.column("W_relative_error");
    double       max_dR_c = 0.0, sum_rel = 0.0;
    std::size_t  n = 0;
    for (std::size_t i = 0; i < z.size(); ++i)
      if (z[i] >= window_low * H && z[i] <= window_high * H && std::isfinite(dR_c[i]) &&
          std::isfinite(rel[i]))
      {
        max_dR_c = std::max(max_dR_c, std::abs(dR_c[i]));
        sum_rel += rel[i];
        ++n;
      }
    const double width_error = n > 0 ? sum_rel / n : nan;
    if (n == 0)
      max_dR_c = nan;
    const double torque_ratio           = cmp["torque_ratio_continuum_over_dem"].is_number()
                                              ? cmp["torque_ratio_continuum_over_dem"].get<double>()
                                              : nan;
    result["heights_compared"]          = n;
    result["window_m"]                  = {window_low * H, window_high * H};
    result["mean_diameter_m"]           = d;
    result["max_abs_dR_c_mm"]           = finite_or_null(max_dR_c * 1e3);
    result["max_abs_dR_c_diameters"]    = finite_or_null(max_dR_c / d);
    result["mean_relative_width_error"] = finite_or_null(width_error);
    result["mean_relative_width_error_all_heights"] = cmp.value("mean_relative_width_error", nan);
    result["torque_continuum_Nm"] = cmp.value("torque_continuum_Nm", nlohmann::json());
    result["torque_dem_Nm"]       = cmp.value("torque_dem_Nm", nlohmann::json());
    result["torque_ratio"]        = finite_or_null(torque_ratio);
    result["targets"]             = {
                    {"R_c_within_1_diameter", std::isfinite(max_dR_c) && max_dR_c <= target_dR_c_diameters * d},
                    {"width_error_within_20_percent",
                     std::isfinite(width_error) && width_error <= target_width_error},
                    {"torque_within_10_percent",
                     std::isfinite(torque_ratio) && std::abs(torque_ratio - 1.0) <= target_torque_deviation}};
    std::cout << "study: " << key << ": max |dR_c| = " << max_dR_c * 1e3 << " mm (" << max_dR_c / d
              << " d), mean relative width error " << width_error << ", torque ratio "
              << torque_ratio << std::endl;
    results[r.name][model] = result;
  }
  catch (const std::exception &e)
  {
    step.status = "failed";
    step.note   = std::string("comparison unreadable: ") + e.what();
  }
  write_json("running");
}



void Study::run_heldout(const RunRow &r)
{
  const std::string d             = dir("band/" + r.name);
  Step             &band          = new_step("band/" + r.name, d, d + "/calibrate.log");
  band.command                    = calibrate_command(cg_dir(r), false, d, false);
  bool                     all_cg = true;
  std::vector<std::string> inputs = {p.calibration_file, cg_dir(r) + "/cg_summary.json"};
  for (const auto &f : rows)
    if (f.role == Role::fit || &f == &r)
    {
      const auto &s = steps["cg/" + f.name].status;
      all_cg        = all_cg && (s == "done" || s == "reused");
      inputs.push_back(cg_dir(f) + "/cg_summary.json");
    }
  if (all_cg)
    run_step(band, d + "/calibration.json", inputs);
  else
  {
    band.status = "not run";
    band.note   = "a DEM run or coarse graining it needs failed";
  }
  for (const Model m : p.models)
  {
    predict(r, m);
    evaluate(r, m);
  }
}



void Study::write_json(const std::string &status)
{
  nlohmann::json j;
  j["status"]           = status;
  j["parameter_file"]   = parameter_file;
  j["output_directory"] = out.path();
  nlohmann::json models = nlohmann::json::array();
  for (const Model m : p.models)
    models.push_back(enum_name(m, model_names));
  j["models"]        = models;
  j["parallel_runs"] = p.parallel_runs;
  j["dem_directory"] = p.dem_directory.empty() ? dir("dem") : p.dem_directory;
  j["excluded_runs"] = p.excluded_runs;
  j["targets"]       = {{"max_abs_dR_c_diameters", target_dR_c_diameters},
                        {"mean_relative_width_error", target_width_error},
                        {"torque_ratio_deviation", target_torque_deviation},
                        {"height_window_fraction_of_H", {window_low, window_high}}};
  for (const auto &r : rows)
  {
    nlohmann::json run = {
        {"name", r.name}, {"role", enum_name(r.role, role_names)}, {"cg_start_time_s", r.cg_start}};
    for (const auto &[entry, value] : r.dem_values)
      run["dem_parameters"][entry] = value;
    j["runs"].push_back(run);
  }
  std::map<std::string, double> timings;
  std::size_t                   failed = 0;
  for (const auto &key : order)
  {
    const Step &s   = steps.at(key);
    j["steps"][key] = s.to_json();
    timings[key.substr(0, key.find('/'))] += s.wall_time;
    failed += s.status == "failed" ? 1 : 0;
  }
  j["failed_steps"] = failed;
  // DEM cost: wall time x threads of every finished DEM run (its summary.json)
  double core_seconds = 0.0;
  for (const auto &r : rows)
    if (fs::exists(dem_dir(r) + "/summary.json"))
      try
      {
        const auto s = read_json(dem_dir(r) + "/summary.json");
        core_seconds += s.value("wall_time_s", 0.0) * s.value("threads", 1.0);
      }
      catch (const std::exception &)
      {
      }
  j["dem_core_hours"] = core_seconds / 3600.0;
  j["timings_s"]      = timings; // reused steps: the time they took when they ran
  j["timings_s"]["total"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The coefficient table as calibrate wrote it (with its ensemble statistics, if any).
  const std::string calibration = dir("calibrate") + "/calibration.json";
  if (steps.count("calibrate") &&
      (steps["calibrate"].status == "done" || steps["calibrate"].status == "reused") &&
      fs::exists(calibration))
  {
    try
    {
      const auto      c = read_json(calibration);
      nlohmann::json &t = j["calibration"];
      t["coefficients"] = c.value("coefficients", nlohmann::json::object());
      for (const char *key :
           {"ensemble", "creep_rate_law", "nonlocal_fit", "mean_volume_fraction", "n_dry_points"})
        t[key] = c.contains(key) ? c[key] : nlohmann::json(nullptr);
      if (t["nonlocal_fit"].is_object())
      {
        // the fit's number, not its history of trial solves
        const auto &f     = t["nonlocal_fit"];
        t["nonlocal_fit"] = {{"A", f.value("A", nlohmann::json())},
                             {"standard_error", f.value("standard_error", nlohmann::json())},
                             {"converged", f.value("converged", false)},
                             {"status", f.value("status", "")},
                             {"local_law", f.value("local_law", "")}};
      }
    }
    catch (const std::exception &e)
    {
      j["calibration"] = {{"error", e.what()}};
    }
  }
  j["heldout"] = results;
  add_build_info(j);
  out.write("study.json", j.dump(2) + "\n");
}



void Study::plot() const
{
  if (!p.plot || !plots_enabled())
    return;
  const std::string script = scripts_directory() + "/plot_study.py";
  const std::string done   = "study.json is complete.";
  if (!fs::exists(script))
  {
    std::cerr << "study: notice: study.png not written (no plotting script " << script << "); "
              << done << "\n";
    return;
  }
  std::error_code ec;
  fs::remove(out.file("study.png"), ec); // not the picture of an earlier study
  const int code = run_process("study", {p.python, script, out.path()}, "");
  if (code != 0)
    std::cerr << "study: notice: study.png not written ("
              << (code == 127  ? p.python + " not found"
                  : code == 75 ? p.python + " has no matplotlib; install python3-matplotlib"
                               : "plot_study.py failed, exit code " + std::to_string(code))
              << "); " << done << "\n";
}



void Study::run()
{
  run_dem_and_cg();
  run_calibration();
  for (const auto &r : rows)
    if (r.role == Role::heldout)
      run_heldout(r);
  std::vector<std::string> failed;
  for (const auto &key : order)
    if (steps.at(key).status == "failed")
      failed.push_back(key + " (exit code " + std::to_string(steps.at(key).exit_code) + ")");
  write_json(failed.empty() ? "complete" : "failed");
  plot();
  std::cout << "study: wrote " << out.file("study.json") << std::endl;
  if (!failed.empty())
    throw ComputationError(std::to_string(failed.size()) +
                           " step(s) failed: " + join(failed, ", ") + "; see their logs and " +
                           out.file("study.json") + ".");
}



void run_study(const StudyParameters    &parameters,
               const ParameterOptions   &options,
               dealii::ParameterHandler &prm)
{
  auto rows = read_runs_table(parameters.runs_table);
  for (const auto &name : parameters.excluded_runs)
  {
    const auto it =
        std::find_if(rows.begin(), rows.end(), [&](const RunRow &r) { return r.name == name; });
    if (it == rows.end())
      throw InputError("Parameter 'Study/Exclude runs': '" + name +
                       "' is not the name of a run "
                       "of '" +
                       parameters.runs_table + "'.");
    rows.erase(it);
  }
  std::size_t n_fit = 0, n_heldout = 0;
  for (const auto &r : rows)
    (r.role == Role::fit ? n_fit : n_heldout) += 1;
  if (n_fit == 0)
    throw InputError("Runs table '" + parameters.runs_table + "' has no run with role 'fit'.");
  if (!parameters.nonlocal_band_run.empty())
  {
    bool found = false;
    for (const auto &r : rows)
      found = found || (r.role == Role::fit && r.name == parameters.nonlocal_band_run);
    if (!found)
      throw InputError("Parameter 'Calibration/Nonlocal band run' = '" +
                       parameters.nonlocal_band_run + "' is not the name of a fit run of '" +
                       parameters.runs_table + "'.");
  }
  Study study(parameters, rows, options.input.parameter_file);
  study.check_dem_parameters();
  study.check_finished_dem_runs();
  RunDirectory(parameters.output_directory).record_parameters(options.input, prm);
  std::cout << "study: " << rows.size() << " runs (" << n_fit << " fit, " << n_heldout
            << " held out) into " << parameters.output_directory << std::endl;
  study.run();
}
} // namespace



void add_study_command(CLI::App &app)
{
  add_parameter_command<StudyParameters>(
      app,
      "study",
      "Calibrate and predict: granflow dem for every run of a runs table (finished runs are "
      "kept), cg, calibrate on the fit runs, then for each held-out run its DEM band, granflow "
      "solve in its cell with the calibrated rheology (local and/or nonlocal) and granflow "
      "compare; writes study.json and study.png. A failed step is recorded, the independent "
      "ones go on, and the study exits 3.",
      {{"Study/Runs table", PathKind::input},
       {"Base files/DEM", PathKind::input},
       {"Base files/Coarse graining", PathKind::input},
       {"Base files/Calibration", PathKind::input},
       {"Base files/Local solve", PathKind::input},
       {"Base files/Nonlocal solve", PathKind::input}},
      run_study);
}
} // namespace granflow::app
