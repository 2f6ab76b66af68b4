// Tests of input handling and atomic output (core/).
#include "core/atomic_file.h"
#include "core/build_info.h"
#include "core/csv_table.h"
#include "core/erf_profile_fit.h"
#include "core/input_error.h"
#include "core/input_paths.h"
#include "core/parameter_helpers.h"
#include "core/parameter_input.h"
#include "core/progress.h"
#include "core/run_directory.h"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace granflow;

namespace
{
std::string read_file(const std::string &path)
{
  std::ifstream      in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}



std::filesystem::path fresh_directory(const std::string &name)
{
  const auto dir = std::filesystem::temp_directory_path() / ("granflow_core_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}



void declare(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Geometry");
  prm.declare_entry("Outer radius", "0.11", dealii::Patterns::Double(0), "R_o [m]");
  prm.enter_subsection("Mesh");
  prm.declare_entry("Refinements", "3", dealii::Patterns::Integer(0, 10), "global refinements");
  prm.leave_subsection();
  prm.leave_subsection();
}
} // namespace



TEST(AtomicFile, WritesAndReplaces)
{
  const auto dir  = fresh_directory("atomic");
  const auto path = (dir / "a.csv").string();
  write_file_atomically(path, "x,y\n1,2\n");
  EXPECT_EQ(read_file(path), "x,y\n1,2\n");
  write_file_atomically(path, "x,y\n3,4\n");
  EXPECT_EQ(read_file(path), "x,y\n3,4\n");
  // no temporary left behind
  int n = 0;
  for ([[maybe_unused]] const auto &e : std::filesystem::directory_iterator(dir))
    ++n;
  EXPECT_EQ(n, 1);
}



TEST(AtomicFile, UncommittedOutputLeavesOldFile)
{
  const auto dir  = fresh_directory("uncommitted");
  const auto path = (dir / "summary.json").string();
  write_file_atomically(path, "old");
  {
    AtomicOutputFile file(path);
    file.stream() << "half written";
    // destroyed without commit(), e.g. by an exception
  }
  EXPECT_EQ(read_file(path), "old");
  {
    AtomicOutputFile file(path);
    file.stream() << "new";
    file.commit();
  }
  EXPECT_EQ(read_file(path), "new");
  EXPECT_THROW(write_file_atomically((dir / "missing" / "x").string(), "x"), std::runtime_error);
}



TEST(ParameterInput, FileThenOverrides)
{
  const auto dir      = fresh_directory("prm");
  const auto prm_file = (dir / "run.prm").string();
  std::ofstream(prm_file) << "subsection Geometry\n  set Outer radius = 0.2\n"
                             "  subsection Mesh\n    set Refinements = 4\n  end\nend\n";
  dealii::ParameterHandler prm;
  declare(prm);
  read_parameters(prm, {prm_file, {"Geometry/Mesh/Refinements=6"}});
  prm.enter_subsection("Geometry");
  EXPECT_EQ(prm.get_double("Outer radius"), 0.2);
  prm.enter_subsection("Mesh");
  EXPECT_EQ(prm.get_integer("Refinements"), 6);
  prm.leave_subsection();
  prm.leave_subsection();
}



TEST(ParameterInput, ErrorsNameTheEntry)
{
  const auto dir        = fresh_directory("prm_errors");
  auto       message_of = [&](const ParameterInput &input)
  {
    dealii::ParameterHandler prm;
    declare(prm);
    try
    {
      read_parameters(prm, input);
    }
    catch (const InputError &e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // out of range from --set
  auto m = message_of({"", {"Geometry/Mesh/Refinements=12"}});
  EXPECT_NE(m.find("Geometry/Mesh/Refinements"), std::string::npos) << m;
  EXPECT_NE(m.find("12"), std::string::npos) << m;
  EXPECT_NE(m.find("0...10"), std::string::npos) << m;
  // unknown entry and unknown subsection
  m = message_of({"", {"Geometry/Inner radius=0.01"}});
  EXPECT_NE(m.find("unknown parameter 'Geometry/Inner radius'"), std::string::npos) << m;
  m = message_of({"", {"Geometri/Outer radius=0.01"}});
  EXPECT_NE(m.find("unknown subsection 'Geometri'"), std::string::npos) << m;
  // no '='
  m = message_of({"", {"Geometry/Outer radius"}});
  EXPECT_NE(m.find("expected"), std::string::npos) << m;
  // bad value and unknown entry in a file
  const auto bad_value = (dir / "bad_value.prm").string();
  std::ofstream(bad_value) << "subsection Geometry\n  set Outer radius = -1\nend\n";
  m = message_of({bad_value, {}});
  EXPECT_NE(m.find("Outer radius"), std::string::npos) << m;
  EXPECT_NE(m.find("-1"), std::string::npos) << m;
  const auto unknown = (dir / "unknown.prm").string();
  std::ofstream(unknown) << "subsection Geometry\n  set Radius = 1\nend\n";
  m = message_of({unknown, {}});
  EXPECT_NE(m.find("Radius"), std::string::npos) << m;
  // missing file
  m = message_of({(dir / "nope.prm").string(), {}});
  EXPECT_NE(m.find("Cannot open parameter file"), std::string::npos) << m;
}



TEST(RunDirectory, RecordsInputAndFullParameters)
{
  const auto dir      = fresh_directory("run");
  const auto prm_file = (dir / "in.prm").string();
  std::ofstream(prm_file) << "subsection Geometry\n  set Outer radius = 0.3\nend\n";
  dealii::ParameterHandler prm;
  declare(prm);
  const ParameterInput input{prm_file, {"Geometry/Mesh/Refinements=5"}};
  read_parameters(prm, input);
  RunDirectory run((dir / "out" / "nested").string());
  run.record_parameters(input, prm);
  const auto original = read_file(run.file("original.prm"));
  EXPECT_NE(original.find("set Outer radius = 0.3"), std::string::npos);
  EXPECT_NE(original.find("--set \"Geometry/Mesh/Refinements=5\""), std::string::npos);
  const auto full = read_file(run.file("parameters.prm"));
  EXPECT_NE(full.find("Refinements = 5"), std::string::npos) << full;
  EXPECT_NE(full.find("Outer radius = 0.3"), std::string::npos) << full;
}



TEST(ParameterInput, IncludeIsRelativeToTheIncludingFile)
{
  const auto dir = fresh_directory("include");
  std::filesystem::create_directories(dir / "base");
  std::ofstream(dir / "base" / "cell.prm")
      << "subsection Geometry\n  set Outer radius = 0.25\n  subsection Mesh\n"
         "    set Refinements = 2\n  end\nend\n";
  std::ofstream(dir / "study.prm") << "# a study on top of the base cell\ninclude base/cell.prm\n"
                                      "subsection Geometry\n  subsection Mesh\n"
                                      "    set Refinements = 7\n  end\nend\n";
  dealii::ParameterHandler prm;
  declare(prm);
  read_parameters(prm, {(dir / "study.prm").string(), {}});
  prm.enter_subsection("Geometry");
  EXPECT_EQ(prm.get_double("Outer radius"), 0.25); // from the included file
  prm.enter_subsection("Mesh");
  EXPECT_EQ(prm.get_integer("Refinements"), 7); // the including file wins
  prm.leave_subsection();
  prm.leave_subsection();
  std::ofstream(dir / "cycle.prm") << "include cycle.prm\n";
  dealii::ParameterHandler prm2;
  declare(prm2);
  EXPECT_THROW(read_parameters(prm2, {(dir / "cycle.prm").string(), {}}), InputError);
}



namespace
{
// omega(r) = A + B erf((r - R_c)/W) on n uniform radii in [lo, hi], and the exact fit.
struct Profile
{
  std::vector<double> r, omega;
  ErfProfileFit       fit;
};

Profile erf_profile(const double A, const double B, const double R_c, const double W)
{
  Profile p;
  for (int j = 0; j < 60; ++j)
  {
    p.r.push_back(0.0147 + (0.110 - 0.0147) * j / 59.0);
    p.omega.push_back(A + B * std::erf((p.r.back() - R_c) / W));
  }
  p.fit.A         = A;
  p.fit.B         = B;
  p.fit.R_c       = R_c;
  p.fit.W         = W;
  p.fit.converged = true;
  return p;
}
} // namespace



// The band-fit sanity rule: a band with both plateaus inside the cell passes; a centre outside
// the cell, a band leaning on a wall, a vanishing step and a failed fit are "no band".
TEST(BandFitRule, AcceptsABandAndNamesWhyOthersAreNone)
{
  const double lo = 0.0147, hi = 0.110;
  auto         band = erf_profile(0.5, 0.5, 0.07, 0.008);
  EXPECT_EQ(band_fit_rejection(band.fit, band.r, band.omega, lo, hi), "");
  // The same profile decreasing with r (B < 0): the static side is the outer one.
  auto mirrored = erf_profile(0.5, -0.5, 0.07, 0.008);
  EXPECT_EQ(band_fit_rejection(mirrored.fit, mirrored.r, mirrored.omega, lo, hi), "");

  auto outside = erf_profile(0.5, 0.5, -0.0663, 0.05);
  EXPECT_EQ(band_fit_rejection(outside.fit, outside.r, outside.omega, lo, hi),
            "centre_outside_cell");
  // Everything rotates but a boundary layer at the static inner wall.
  auto wall = erf_profile(0.5, 0.5, lo + 0.001, 0.002);
  EXPECT_EQ(band_fit_rejection(wall.fit, wall.r, wall.omega, lo, hi), "no_static_plateau");
  auto outer_wall = erf_profile(0.5, 0.5, hi - 0.001, 0.002);
  EXPECT_EQ(band_fit_rejection(outer_wall.fit, outer_wall.r, outer_wall.omega, lo, hi),
            "no_rotating_plateau");
  auto flat = erf_profile(0.95, 0.05, 0.06, 0.01);
  EXPECT_EQ(band_fit_rejection(flat.fit, flat.r, flat.omega, lo, hi), "no_step");
  band.fit.R_c = std::nan("");
  EXPECT_EQ(band_fit_rejection(band.fit, band.r, band.omega, lo, hi), "no_fit");
}



TEST(BuildInfo, VersionAndHashInSummaries)
{
  EXPECT_FALSE(version().empty());
  EXPECT_FALSE(git_hash().empty());
  EXPECT_EQ(version_string(), "granflow " + version() + " (git " + git_hash() + ")");
  nlohmann::json j;
  add_build_info(j);
  EXPECT_EQ(j["granflow_version"], version());
  EXPECT_EQ(j["git_hash"], git_hash());
}



TEST(Progress, DurationsForPeople)
{
  EXPECT_EQ(format_duration(42.4), "42 s");
  EXPECT_EQ(format_duration(200), "3 min 20 s");
  EXPECT_EQ(format_duration(7500), "2 h 05 min");
  EXPECT_EQ(format_duration(-1), "?");
}



namespace
{
enum class Colour
{
  red,
  green
};
const std::vector<std::pair<std::string, Colour>> colour_names = {{"red", Colour::red},
                                                                  {"green", Colour::green}};
} // namespace

TEST(ParameterHelpers, EnumNamesAreExactAndUnknownNamesAreErrors)
{
  EXPECT_EQ(parse_enum("Look/Colour", "green", colour_names), Colour::green);
  EXPECT_EQ(enum_name(Colour::red, colour_names), "red");
  EXPECT_EQ(selection_of(colour_names), "red|green");
  try
  {
    parse_enum("Look/Colour", "Green", colour_names);
    FAIL() << "an unknown name must not fall back to a default";
  }
  catch (const InputError &e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("'Look/Colour'"), std::string::npos) << m;
    EXPECT_NE(m.find("red | green"), std::string::npos) << m;
  }
}

TEST(ParameterHelpers, RangeErrorsNameEntryAndValue)
{
  EXPECT_EQ(number_string(0.1), "0.1");
  EXPECT_EQ(number_string(1.0 / 3.0, 4), "0.3333");
  EXPECT_NO_THROW(require_positive("Geometry/Inner radius", 0.02));
  for (const double bad : {0.0, -1.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(require_positive("Geometry/Inner radius", bad), InputError);
  try
  {
    throw_out_of_range("Geometry/Inner radius", -2.5, "it must be > 0");
  }
  catch (const InputError &e)
  {
    EXPECT_STREQ(e.what(),
                 "Parameter 'Geometry/Inner radius' = -2.5 is out of range: it must be > 0.");
  }
  EXPECT_EQ(split_list("a, b,,c"), (std::vector<std::string>{"a", "b", "c"}));
}



// One rule for every command: relative input paths in a parameter file are relative to that
// file's folder, the same entry given with --set to the working directory; lists item by item.
TEST(InputPaths, RelativeToTheParameterFileOrToTheShellForSet)
{
  const auto dir = fresh_directory("input_paths");
  std::filesystem::create_directories(dir / "files");
  std::ofstream(dir / "files" / "cg.prm")
      << "subsection Input\n  set Snapshot files = ../output/run/snapshots/*.h5\n"
         "  set Runs = ../output/a, /data/b,, c\n  set Spare = \nend\n";
  const auto declare_paths = [](dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Input");
    prm.declare_entry("Snapshot files", "", dealii::Patterns::Anything());
    prm.declare_entry("Runs", "", dealii::Patterns::Anything());
    prm.declare_entry("Spare", "", dealii::Patterns::Anything());
    prm.leave_subsection();
  };
  const std::vector<PathEntry> entries = {{"Input/Snapshot files", PathKind::input},
                                          {"Input/Runs", PathKind::input_list},
                                          {"Input/Spare", PathKind::input}};
  const std::string folder = std::filesystem::absolute(dir / "files").lexically_normal().string();
  const std::string root   = std::filesystem::absolute(dir).lexically_normal().string();
  {
    dealii::ParameterHandler prm;
    declare_paths(prm);
    const ParameterInput input{(dir / "files" / "cg.prm").string(), {}};
    read_parameters(prm, input);
    resolve_input_paths(prm, input, entries);
    prm.enter_subsection("Input");
    EXPECT_EQ(prm.get("Snapshot files"), root + "/output/run/snapshots/*.h5");
    EXPECT_EQ(prm.get("Runs"), root + "/output/a,/data/b," + folder + "/c");
    EXPECT_EQ(prm.get("Spare"), ""); // empty stays empty: "not given"
    prm.leave_subsection();
  }
  {
    dealii::ParameterHandler prm;
    declare_paths(prm);
    const ParameterInput input{(dir / "files" / "cg.prm").string(),
                               {"Input/Snapshot files=mine/*.h5"}};
    read_parameters(prm, input);
    resolve_input_paths(prm, input, entries);
    prm.enter_subsection("Input");
    EXPECT_EQ(prm.get("Snapshot files"),
              (std::filesystem::current_path() / "mine/*.h5").lexically_normal().string());
    EXPECT_EQ(prm.get("Runs"), root + "/output/a,/data/b," + folder + "/c"); // not overridden
    prm.leave_subsection();
  }
}



// Integers of any type print all their digits (defaults of counts and seeds).
TEST(ParameterHelpers, IntegersPrintAllDigits)
{
  EXPECT_EQ(number_string(std::size_t{100}), "100");
  EXPECT_EQ(number_string(-3), "-3");
  EXPECT_EQ(number_string(std::uint64_t{20180101}), "20180101");
  EXPECT_EQ(number_string(true), "true");
}



// Files from other programs: header case, extra trailing fields, the line of each row.
TEST(CsvTable, ReadOptionsForForeignFiles)
{
  const auto dir  = fresh_directory("csv_options");
  const auto path = (dir / "t.csv").string();
  std::ofstream(path) << "# units\nFrame,X\n\n1,2.5,extra\n# comment\n3,nan\n";

  EXPECT_THROW(CsvTable::read(path), InputError); // 3 fields, the header has 2

  CsvTable::ReadOptions options;
  options.lower_case_names   = true;
  options.allow_extra_fields = true;
  const CsvTable t           = CsvTable::read(path, options);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"frame", "x"}));
  ASSERT_EQ(t.n_rows(), 2u);
  EXPECT_EQ(t.line_number(0), 4u);
  EXPECT_EQ(t.line_number(1), 6u);
  EXPECT_EQ(t.column("x")[0], 2.5);
  EXPECT_TRUE(std::isnan(t.column("x")[1]));

  double v = 0.0;
  EXPECT_TRUE(parse_finite_number("2.5", v));
  EXPECT_EQ(v, 2.5);
  for (const std::string bad : {"", "nan", "inf", "-inf", "2.5x", "2 "})
    EXPECT_FALSE(parse_finite_number(bad, v)) << bad;
}
