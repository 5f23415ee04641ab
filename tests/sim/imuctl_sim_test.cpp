// End to end: the real imuctl binary runs the lecture's quiz scenario; its TUM output must hold the
// hand-derived answer (see quiz_test.cpp) at t = 0.02 s.

#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/tum_trajectory.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::string kImuctl = std::string(IMUD_BINARY_DIR) + "/daemon/imuctl";

const char* const kQuizToml = R"([body]
mass = 1.0
inertia = [0.4, 0.4, 0.4]
position = [0.0, 0.0, 0.0]
orientation = [1.0, 0.0, 0.0, 0.0]
velocity = [0.0, 0.0, 0.0]
angular_velocity = [0.0, 0.0, 0.0]
[world]
gravity = [0.0, -9.81, 0.0]
[[force]]
vector = [3.4641016151377544, 2.0, 0.0]
point = [-1.0, 0.0, 0.0]
start = 0.0
duration = 0.01
[integrator]
method = "explicit-euler"
step = 0.01
[run]
duration = 0.02
)";

struct ImuctlRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ImuctlRun run_imuctl(const std::string& args) {
  // ctest runs these tests in parallel: each test's output files carry its own name.
  const std::string dir = testing::TempDir();
  const std::string tag = std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) +
                          "_" + std::to_string(::getpid());
  const std::string out = dir + "imuctl_sim_" + tag + ".out", err = dir + "imuctl_sim_" + tag + ".err";
  const int status = std::system((kImuctl + " " + args + " >" + out + " 2>" + err).c_str());
  ImuctlRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ImuctlSim, QuizScenarioWritesTheHandDerivedAnswer) {
  const std::string scenario = write_file("imud_quiz.toml", kQuizToml);
  const std::string tum = testing::TempDir() + "imud_quiz.tum";
  const std::string csv = testing::TempDir() + "imud_quiz.csv";
  const ImuctlRun r = run_imuctl("sim " + scenario + " --truth " + tum + " --imu " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const auto poses = imud::formats::read_tum_file(tum);
  ASSERT_EQ(poses.size(), 3u);  // t = 0, h, 2h
  EXPECT_EQ(poses[0].timestamp_ns, 0);
  EXPECT_EQ(poses[1].timestamp_ns, 10'000'000);
  const auto& last = poses.back();
  EXPECT_EQ(last.timestamp_ns, 20'000'000);
  // x2 = h² (F/m + g) = 1e-4 · (2√3, 2 − 9.81, 0); q2 = [1, 0, 0, −2.5e-4] / √(1 + 6.25e-8).
  EXPECT_NEAR(last.position_m.x(), 3.4641016151377544e-4, 1e-15);
  EXPECT_NEAR(last.position_m.y(), -7.81e-4, 1e-15);
  EXPECT_NEAR(last.position_m.z(), 0.0, 1e-15);
  EXPECT_NEAR(last.q_world_body.w(), 1.0 / std::sqrt(1.0 + 6.25e-8), 1e-15);
  EXPECT_NEAR(last.q_world_body.x(), 0.0, 1e-15);
  EXPECT_NEAR(last.q_world_body.y(), 0.0, 1e-15);
  EXPECT_NEAR(last.q_world_body.z(), -2.5e-4 / std::sqrt(1.0 + 6.25e-8), 1e-15);

  // 200 Hz IMU over [0, 0.02]: samples at 0, 5, 10, 15, 20 ms, with magnetometer columns.
  imud::formats::EurocCsvReader reader(csv);
  imud::fusion::ImuSample s;
  int count = 0;
  while (reader.next(s)) {
    EXPECT_EQ(s.timestamp_ns, count * 5'000'000LL);
    EXPECT_TRUE(s.mag_uT.has_value());
    ++count;
  }
  EXPECT_EQ(count, 5);
  EXPECT_THAT(r.out, testing::HasSubstr("t 0.020000000"));
}

TEST(ImuctlSim, BadScenarioFailsNamingFileAndKey) {
  const std::string scenario = write_file("imud_bad.toml", "[body]\nmass = -1\ninertia = [1, 1, 1]\n");
  const ImuctlRun r = run_imuctl("sim " + scenario + " --truth " + testing::TempDir() + "imud_bad.tum");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, testing::HasSubstr(scenario + ": body.mass: must be > 0, got -1"));
}

TEST(ImuctlSim, BuiltinNeedsADurationAndRunsWithOne) {
  const std::string tum = testing::TempDir() + "imud_turntable.tum";
  EXPECT_EQ(run_imuctl("sim turntable --truth " + tum).exit_code, 1);
  const ImuctlRun r = run_imuctl("sim turntable --duration 0.5 --truth " + tum);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(imud::formats::read_tum_file(tum).size(), 501u);  // 1 ms steps, t = 0 included
  const ImuctlRun list = run_imuctl("sim --list");
  EXPECT_EQ(list.out, "at-rest\nturntable\ntumbling\nwobble\n");
}

}  // namespace
