// DEM checkpoints: named fields (version 4), and the fixed layouts of versions 2 and 3 still read.
#include "core/input_error.h"
#include "dem_calibration/dem/checkpoint_fields.h"
#include "dem_calibration/dem/engine.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

using namespace granflow::dem;

namespace
{
const std::string fixture = std::string(GRANFLOW_DEM_TEST_DATA) + "/engine_checkpoint_v3.bin";

std::string read_bytes(const std::string &path)
{
  std::ifstream      in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void load_bytes(Engine &e, const std::string &bytes, const std::string &source)
{
  std::istringstream in(bytes, std::ios::binary);
  e.load(in, source);
}

std::string save_bytes(const Engine &e)
{
  std::ostringstream out(std::ios::binary);
  e.save(out);
  return out.str();
}

std::string error_of(Engine &e, const std::string &bytes, const std::string &source)
{
  try
  {
    load_bytes(e, bytes, source);
  }
  catch (const granflow::InputError &error)
  {
    return error.what();
  }
  return "";
}

/** 300 steps from the fixture give what the code that wrote it gave (tests/dem/data/README.md).
 * The run is deterministic for a thread count: the values agree to the last bit; 1e-12
 * relative allows for a future compiler that orders a sum differently. */
void expect_the_continued_state_of_the_fixture(Engine &e)
{
  e.run(300);
  const auto near = [](const double value, const double expected)
  { EXPECT_NEAR(value, expected, 1e-12 * std::abs(expected)); };
  EXPECT_EQ(e.steps(), 16963u);
  near(e.time(), 0.12516539614190819);
  const auto energy = e.energy();
  near(energy.kinetic, 1.9893908853787542e-05);
  near(energy.rotational, 2.483297217720116e-07);
  near(energy.elastic, 1.9526165163919483e-06);
  near(energy.gravitational, 7.3381046132081764e-05);
  EXPECT_EQ(energy.contacts, 35u);
  EXPECT_EQ(energy.bridges, 147u);
  near(energy.liquid_films, 7.3389440431522299e-10);
  near(energy.liquid_bridges, 4.9661055956847701e-09);
  EXPECT_EQ(e.liquid_events().formations, 41u);
  EXPECT_EQ(e.liquid_events().ruptures, 90u);
  const auto torques = e.wall_torques();
  near(torques.first, 1.9255836261972977e-05);
  near(torques.second, 1.232298533982753e-08);
  const std::size_t i = e.index_of(169);
  near(e.position[i].x, 0.0013591583275911129);
  near(e.position[i].y, 0.0011974320950976225);
  near(e.position[i].z, 0.026363243898072011);
  near(e.velocity[i].x, -0.28658183074700794);
  near(e.velocity[i].y, -0.090870115604173879);
  near(e.velocity[i].z, -0.009361702493746453);
}
} // namespace

TEST(DemCheckpoint, ReadsTheStoredVersion3Checkpoint)
{
  Engine e(2);
  load_bytes(e, read_bytes(fixture), fixture);
  EXPECT_EQ(e.size(), 170u);
  EXPECT_EQ(e.n_free(), 114u);
  EXPECT_EQ(e.steps(), 16663u);
  EXPECT_EQ(e.contact.adhesion, AdhesionModel::willett);
  EXPECT_TRUE(e.contact.liquid_migration);
  EXPECT_EQ(e.contact.surface_tension, 0.01);
  EXPECT_EQ(e.contact.normal_stiffness, 120);
  EXPECT_EQ(e.periodicity.kind, Periodicity::Kind::box);
  EXPECT_TRUE(e.walls_moving);
  EXPECT_EQ(e.velocity_samples, 16663u); // summed since the start, never reset
  expect_the_continued_state_of_the_fixture(e);
}

TEST(DemCheckpoint, Version4RoundTripKeepsEveryBit)
{
  // v3 -> v4 -> engine -> v4: the same bytes, and the same trajectory as from the v3 file.
  Engine from_v3(2);
  load_bytes(from_v3, read_bytes(fixture), fixture);
  const std::string v4 = save_bytes(from_v3);
  std::uint32_t     version;
  std::memcpy(&version, v4.data() + 8, sizeof version);
  EXPECT_EQ(version, 4u);
  Engine from_v4(2);
  load_bytes(from_v4, v4, "v4");
  EXPECT_EQ(save_bytes(from_v4), v4);
  expect_the_continued_state_of_the_fixture(from_v4);
}

TEST(DemCheckpoint, ReadsVersion2)
{
  // Version 2 is version 3 without the velocity averages (frame u8, samples u64, sum of
  // n vectors) at the end: the averaging window starts at the load, the dynamics are the same.
  std::string         v2  = read_bytes(fixture);
  const std::uint32_t two = 2;
  std::memcpy(v2.data() + 8, &two, sizeof two);
  v2.resize(v2.size() - (1 + 8 + 8 + 170 * sizeof(V3)));
  Engine e(2);
  load_bytes(e, v2, "v2");
  EXPECT_EQ(e.velocity_samples, 0u);
  expect_the_continued_state_of_the_fixture(e);
}

TEST(DemCheckpoint, UnknownVersionNamesFileVersionAndSupportedVersions)
{
  for (const std::uint32_t version : {1u, 5u})
  {
    std::string bytes = read_bytes(fixture);
    std::memcpy(bytes.data() + 8, &version, sizeof version);
    Engine            e(1);
    const std::string message = error_of(e, bytes, "old/checkpoint.bin");
    EXPECT_NE(message.find("old/checkpoint.bin"), std::string::npos) << message;
    EXPECT_NE(message.find("version " + std::to_string(version)), std::string::npos) << message;
    EXPECT_NE(message.find("supported versions: 2, 3, 4"), std::string::npos) << message;
  }
  Engine e(1);
  EXPECT_NE(error_of(e, "not a checkpoint at all", "notes.txt").find("notes.txt is not a granflow"),
            std::string::npos);
}

TEST(DemCheckpoint, MissingAndUnknownFieldsAreInputErrors)
{
  Engine source(1);
  load_bytes(source, read_bytes(fixture), fixture);
  Engine e(1);
  {
    // a file with only the first field: the next one the reader asks for is named
    CheckpointWriter w;
    w.add("contact/normal_stiffness", 120.0);
    std::ostringstream out(std::ios::binary);
    w.write(out);
    const std::string message = error_of(e, out.str(), "partial.bin");
    EXPECT_NE(message.find("partial.bin"), std::string::npos) << message;
    EXPECT_NE(message.find("no field 'contact/normal_damping'"), std::string::npos) << message;
  }
  {
    // a field this code does not know (a newer writer's parameter) is not dropped silently
    CheckpointWriter w;
    source.save(w);
    w.add("contact/rolling_friction", 0.1);
    std::ostringstream out(std::ios::binary);
    w.write(out);
    const std::string message = error_of(e, out.str(), "newer.bin");
    EXPECT_NE(message.find("'contact/rolling_friction'"), std::string::npos) << message;
  }
  {
    // a field of the wrong type
    CheckpointWriter w;
    w.add("contact/normal_stiffness", std::uint64_t(120));
    std::ostringstream out(std::ios::binary);
    w.write(out);
    const std::string message = error_of(e, out.str(), "typed.bin");
    EXPECT_NE(message.find("'contact/normal_stiffness' is of type u64, expected f64"),
              std::string::npos)
        << message;
  }
  {
    // a truncated file
    const std::string v4      = save_bytes(source);
    const std::string message = error_of(e, v4.substr(0, v4.size() / 2), "cut.bin");
    EXPECT_NE(message.find("cut.bin is truncated"), std::string::npos) << message;
  }
}
