// Scene files: the jamfarm JSON format and LAMMPS data files.
#include <gtest/gtest.h>

#include <sstream>

#include "engine/engine.hpp"
#include "engine/scene_io.hpp"
#include "test_scenes.hpp"

namespace jamfarm {
namespace {

Scene some_scene() {
  Scene s;
  s.box = Box{6, 6, 4, false};
  s.model = paper_model(0.25);
  Random rng(5);
  add_plates(s, PlateSpec{}, rng);
  s.grains.add(Vec3(1.1, 2.2, 1.0 / 3.0), 1.0, 1.0);
  s.grains.add(Vec3(3.0, 2.0, 2.0), 0.9, 0.8);
  s.grains.v[1] = Vec3(0.1, -1.0 / 7.0, 3e-17);
  s.grains.omega[0] = Vec3(1, 2, 3);
  s.top.displacement = Vec2(12.5, -0.25);
  s.top.velocity = Vec2(3, 0.1);
  s.history.push_back({0, 1, Vec3(1e-5, -2e-6, 1.0 / 3e6)});
  s.time = 1.25;
  s.step = 12500;
  return s;
}

TEST(SceneJson, RoundTripIsBitExact) {
  const Scene s = some_scene();
  std::stringstream io;
  write_scene_json(s, io);
  const Scene r = read_scene_json(io, "mem");
  ASSERT_EQ(r.grains.size(), s.grains.size());
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    EXPECT_EQ(r.grains.x[i], s.grains.x[i]);
    EXPECT_EQ(r.grains.v[i], s.grains.v[i]);
    EXPECT_EQ(r.grains.omega[i], s.grains.omega[i]);
    EXPECT_EQ(r.grains.diameter[i], s.grains.diameter[i]);
    EXPECT_EQ(r.grains.mass[i], s.grains.mass[i]);
  }
  ASSERT_EQ(r.top.size(), s.top.size());
  for (std::size_t k = 0; k < s.top.size(); ++k) EXPECT_EQ(r.top.x[k], s.top.x[k]);
  EXPECT_EQ(r.top.displacement, s.top.displacement);
  EXPECT_EQ(r.top.velocity, s.top.velocity);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_EQ(r.history[0].u_t, s.history[0].u_t);
  EXPECT_EQ(r.model.mu, s.model.mu);
  EXPECT_EQ(r.model.kt, s.model.kt);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.step, s.step);
}

std::string error_of(const std::string& text) {
  std::stringstream in(text);
  try {
    read_scene_json(in, "bad.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SceneJson, ErrorsNameTheFileAndThePath) {
  EXPECT_NE(error_of("{").find("bad.json: not valid JSON"), std::string::npos);
  const std::string base = R"({"format":"jamfarm-scene","version":1,"box":{"lx":6,"ly":6,"lz":4,"periodic_z":true},)";
  EXPECT_NE(error_of(base + R"("grains":{"x":[[1,1,1]]},"colour":3})").find("bad.json: $.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(base + R"("grains":{"x":[[1,1]]}})").find("$.grains.x[0]: expected [x, y, z]"), std::string::npos);
  EXPECT_NE(error_of(base + R"("grains":{"x":[[1,1,1]],"diameter":[1,2]}})").find("$.grains.diameter"),
            std::string::npos);
  EXPECT_NE(error_of(base + R"("model":{"mu":-1},"grains":{"x":[[1,1,1]]}})").find("mu must be >= 0"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format":"other","version":1})").find("$.format"), std::string::npos);
}

TEST(LammpsData, ReadsAtomStyleSphereWithPlateTypes) {
  // The layout of the reference harness (shared/lammps/gen_init.py): plates of
  // D = 1 spheres centred at z = -0.5 and z = lz + 0.5, box z from -1 to lz + 1.
  const std::string data = R"(LAMMPS data file via write_data

5 atoms
3 atom types

0 6 xlo xhi
0 6 ylo yhi
-1 5 zlo zhi

Atoms # sphere

1 1 1 1.9098593171 1.0 1.0 1.0 0 0 0
2 1 1 1.9098593171 5.9 2.0 2.0 1 0 0
3 2 1 1.9098593171 0.5 0.5 -0.5 0 0 0
4 3 1 1.9098593171 0.5 0.5 4.5 0 0 0
5 3 1 1.9098593171 2.0 0.5 4.5 0 0 0

Velocities

1 0.5 0 0 0 0 1
2 0 0 0 0 0 0
3 0 0 0 0 0 0
4 2.5 0 0 0 0 0
5 2.5 0 0 0 0 0
)";
  std::stringstream in(data);
  const Scene s = read_lammps_data(in, paper_model(0.1), "ref.data");
  EXPECT_EQ(s.grains.size(), 2u);
  EXPECT_EQ(s.bottom.size(), 1u);
  EXPECT_EQ(s.top.size(), 2u);
  EXPECT_NEAR(s.box.lz, 4.0, 1e-12);
  EXPECT_NEAR(s.grains.x[0].z(), 1.0, 1e-12);  // the bottom plate's face is z = 0
  EXPECT_NEAR(s.grains.mass[0], 1.0, 1e-9);   // density 6/pi at D = 1
  EXPECT_EQ(s.grains.v[0], Vec3(0.5, 0, 0));
  EXPECT_EQ(s.grains.omega[0], Vec3(0, 0, 1));
  EXPECT_EQ(s.top.velocity, Vec2(2.5, 0));
  EXPECT_NO_THROW(Engine e(s));
}

TEST(LammpsData, UnknownTypeIsAClearError) {
  std::stringstream in("title\n\n1 atoms\n0 6 xlo xhi\n0 6 ylo yhi\n-1 5 zlo zhi\n\nAtoms # sphere\n\n1 7 1 1 1 1 1\n");
  try {
    read_lammps_data(in, paper_model(0.1), "x.data");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x.data"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jamfarm
