// The online magnetometer calibration kept in the state directory, with real processes and
// sockets: imud on a simulated IMU whose magnetometer has a known hard and soft iron ([imu.mag]
// bias, scale_factor and a symmetric misalignment: m_raw = G m + b, so h = b and S = G⁻¹ up to S's
// scale, which the online estimate fixes by trace S = 3) learns it, writes it on a clean stop, and
// the next imud applies it from its first sample. The truth is the simulator's own, computed here
// with the same scenario (the simulator is deterministic), so every answer is known independently.

#include "imud_process.hpp"

#include "imud/sim/builtin_scenarios.hpp"
#include "imud/sim/scenario.hpp"
#include "imud/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace imud::e2e {
namespace {

namespace fs = std::filesystem;
using fusion::Mat3;
using fusion::Quat;
using fusion::Vec3;

constexpr double kDeg = 180.0 / std::numbers::pi;

// The wobble with its torques tripled (swings of about ±60°: tests/fusion/online_mag_sim_test.cpp,
// where the estimate is ready after 3.5 s), 100 Hz rows of an averaging sensor, and the distortion.
std::string scenario_text() { return read_text((fs::path(IMUD_SOURCE_DIR) / "sim/scenarios/distorted_mag.toml").string()); }
const Vec3 kScenarioHardIron_uT(32.0, -21.0, 14.0);

Mat3 true_soft_iron_scaled() {
  Mat3 g = Mat3::Identity();
  g.diagonal() += Vec3(0.12, -0.10, 0.03);
  g(0, 1) = g(1, 0) = 0.05;
  g(0, 2) = g(2, 0) = -0.04;
  g(1, 2) = g(2, 1) = 0.06;
  const Mat3 s = g.inverse();
  return s * (3.0 / s.trace());
}

Vec3 vec(const json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

/// The simulator's truth at each device timestamp, stepped forward as the ATTs come.
class Truth {
 public:
  explicit Truth(const std::string& text) : sim_(sim::parse_scenario(text, "online-mag-e2e")), field_world_uT_(sim_.scenario().imu.magnetic_field_world_uT) {}
  /// The row stamped t_ns (nullopt when the simulator passed it without a row at that time).
  std::optional<sim::ImuRow> at(std::int64_t t_ns) {
    while (!row_ || row_->sample.timestamp_ns < t_ns) row_ = sim_.advance_to_next_imu_row();
    if (row_->sample.timestamp_ns != t_ns) return std::nullopt;
    return row_;
  }
  Vec3 field_body_uT(const sim::ImuRow& r) const { return r.q_world_body_true.conjugate() * field_world_uT_; }

 private:
  sim::Simulation sim_;
  Vec3 field_world_uT_;
  std::optional<sim::ImuRow> row_;
};

double angle_deg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * kDeg; }

struct MagStateRun {
  std::unique_ptr<ImudProcess> imud;
  std::unique_ptr<Client> client;
  MagStateRun(const ScratchDir& dir, const std::string& tag, std::vector<std::string> extra) {
    std::vector<std::string> args{"--listen", "127.0.0.1:0", "--config", dir.file("imud.toml")};
    args.insert(args.end(), extra.begin(), extra.end());
    imud = std::make_unique<ImudProcess>(args, dir.file(tag + ".log"));
    const auto port = imud->wait_for_port();
    EXPECT_NE(port, 0) << imud->log();
    client = std::make_unique<Client>(port);
    client->send("?WATCH={\"enable\":true,\"json\":true};");
  }
  void stop() {
    imud->signal(SIGTERM);
    EXPECT_EQ(imud->wait_exit(), 0) << imud->log();
  }
};

/// What the first estimates of a run say against the truth: the mean angle between the published
/// (calibrated, body-frame) field and the true body-frame field, the same for the raw readings
/// (what no calibration gives), and the mean orientation error.
struct FirstEstimates {
  double mag_residual_deg = 0.0;
  double raw_residual_deg = 0.0;
  double orientation_error_deg = 0.0;
  std::string first_calibration;  // imud_mag_calibration of the first ATT
  Vec3 first_hard_iron_uT = Vec3::Zero();
  double first_t_s = -1.0;  // its simulated time (the client connects a moment after the start)
  int count = 0;
};

FirstEstimates first_estimates(MagStateRun& run, int n) {
  Truth truth(scenario_text());
  FirstEstimates f;
  while (f.count < n) {
    const json a = run.client->next_of("ATT");
    if (!a.is_object()) break;
    if (!a.contains("mag_x")) continue;
    const auto row = truth.at(a["imud_t_ns"].get<std::int64_t>());
    if (!row) continue;
    if (f.count == 0) {
      f.first_calibration = a.value("imud_mag_calibration", "");
      f.first_hard_iron_uT = vec(a["imud_mag_hard_iron"]);
      f.first_t_s = 1e-9 * static_cast<double>(a["imud_t_ns"].get<std::int64_t>());
    }
    const Vec3 mag(a["mag_x"].get<double>(), a["mag_y"].get<double>(), a["mag_z"].get<double>());
    const Vec3 truth_body = truth.field_body_uT(*row);
    f.mag_residual_deg += angle_deg(mag, truth_body);
    f.raw_residual_deg += angle_deg(*row->sample.mag_uT, truth_body);
    const json& q = a["q_world_body"];
    const Quat q_published(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    f.orientation_error_deg += q_published.angularDistance(row->q_world_body_true) * kDeg;
    ++f.count;
  }
  if (f.count > 0) {
    f.mag_residual_deg /= f.count;
    f.raw_residual_deg /= f.count;
    f.orientation_error_deg /= f.count;
  }
  return f;
}

fs::path only_file(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  EXPECT_EQ(files.size(), 1u);
  return files.empty() ? fs::path() : files[0];
}

TEST(OnlineMagStateE2e, LearntCalibrationIsSavedAndAppliedFromTheFirstSampleAfterARestart) {
  ScratchDir dir("online_mag_state");
  write_text(dir.file("distorted.toml"), scenario_text());
  // 4× real time: the estimate is ready after about 1 s of the test's time.
  write_text(dir.file("imud.toml"), "[[device]]\nuri = \"sim:" + dir.file("distorted.toml") +
                                        "?speed=4\"\n[device.online_mag]\nenabled = true\n");
  const std::string state = dir.file("state");

  // 1. Learn: run until 40 s of simulated time, well past ready; a clean stop writes the file.
  {
    MagStateRun run(dir, "learn", {"--state-dir", state});
    json a;
    double ready_at_s = -1;
    for (int i = 0; i < 40000; ++i) {
      a = run.client->next_of("ATT");
      if (!a.is_object()) break;
      const double t_s = 1e-9 * static_cast<double>(a["imud_t_ns"].get<std::int64_t>());
      if (ready_at_s < 0 && a.value("imud_mag_calibration", "") == "ready") ready_at_s = t_s;
      if (t_s >= 40.0) break;
    }
    ASSERT_TRUE(a.is_object()) << run.imud->log();
    EXPECT_GT(ready_at_s, 0.0) << a.dump();
    std::printf("online estimate ready at %.1f s of simulated time\n", ready_at_s);
    run.stop();
  }
  const fs::path file = only_file(state);
  const json saved = json::parse(read_text(file.string()));
  ASSERT_TRUE(saved.contains("mag_calibration")) << saved.dump(2);
  const json& m = saved["mag_calibration"];
  const Vec3 h_saved = vec(m["hard_iron_uT"]);
  Mat3 s_saved;
  for (int r = 0; r < 3; ++r) s_saved.row(r) = vec(m["soft_iron"][static_cast<std::size_t>(r)]).transpose();
  const double h_error = (h_saved - kScenarioHardIron_uT).norm();
  const double s_error = (s_saved - true_soft_iron_scaled()).norm() / true_soft_iron_scaled().norm();
  std::printf("saved h [%.3f, %.3f, %.3f] uT (truth [32, -21, 14]): error %.3f uT; S error %.2f %%\n", h_saved.x(),
              h_saved.y(), h_saved.z(), h_error, 100 * s_error);
  EXPECT_TRUE(m["ready"].get<bool>());
  EXPECT_GT(m["updates"].get<std::uint64_t>(), 100u);
  ASSERT_EQ(m["covariance"].size(), 8u);
  // The filter's own accuracy on this motion (online_mag_sim_test: 0.26 µT, 0.3 % after 180 s).
  EXPECT_LT(h_error, 0.5);
  EXPECT_LT(s_error, 0.01);

  // 2. Restart: the saved calibration applies from the first estimate (ready, the saved h), so the
  // published field points where the true one does, and the orientation is right from the start.
  FirstEstimates restored;
  {
    MagStateRun run(dir, "restored", {"--state-dir", state});
    restored = first_estimates(run, 50);
    const std::string log = run.imud->log();
    EXPECT_NE(log.find("state restored from " + file.string()), std::string::npos) << log;
    EXPECT_NE(log.find("magnetometer calibration h ["), std::string::npos) << log;
    run.stop();
  }
  ASSERT_EQ(restored.count, 50);
  EXPECT_EQ(restored.first_calibration, "ready");
  EXPECT_LT((restored.first_hard_iron_uT - h_saved).norm(), 1e-9);  // both printed with shortest round-trip digits

  // 3. The same start with no saved state: the configured calibration (none) until ready.
  FirstEstimates fresh;
  {
    ScratchDir empty("online_mag_state_empty");
    MagStateRun run(dir, "fresh", {"--state-dir", empty.file("state")});
    fresh = first_estimates(run, 50);
    run.stop();
  }
  ASSERT_EQ(fresh.count, 50);
  EXPECT_EQ(fresh.first_calibration, "learning");
  std::printf("first 50 estimates (0.5 s, from %.2f s / %.2f s of simulated time): field direction error %.2f deg "
              "restored (raw readings %.2f deg), %.2f deg fresh (raw %.2f deg); orientation error %.2f deg restored, "
              "%.2f deg fresh\n",
              restored.first_t_s, fresh.first_t_s, restored.mag_residual_deg, restored.raw_residual_deg,
              fresh.mag_residual_deg, fresh.raw_residual_deg, restored.orientation_error_deg, fresh.orientation_error_deg);
  // Both windows are right after the start, before a fresh estimate could be ready (3.5 s).
  EXPECT_LT(restored.first_t_s, 1.5);
  EXPECT_LT(fresh.first_t_s, 1.5);
  // One reading's noise alone (BMM150 model: 0.19 µT/√Hz at 100 Hz, 1.9 µT per axis on a 44.7 µT
  // field) turns its direction by a mean of σ√(π/2) = 0.0425 · 1.2533 rad = 3.05°; the restored
  // calibration adds little to that (measured 3.20°).
  EXPECT_LT(restored.mag_residual_deg, 4.0);
  EXPECT_GT(fresh.mag_residual_deg, 10.0 * restored.mag_residual_deg);
  EXPECT_NEAR(fresh.mag_residual_deg, fresh.raw_residual_deg, 0.5);  // uncalibrated: the raw readings
  EXPECT_GT(restored.raw_residual_deg, 10.0 * restored.mag_residual_deg);  // what it would have been without
  EXPECT_LT(restored.orientation_error_deg, 3.0);
  EXPECT_GT(fresh.orientation_error_deg, 3.0 * restored.orientation_error_deg);

  // 4. A saved calibration that does not fit (a covariance of another shape): one log line, the
  // calibration starts from the configured one, and the rest of the file (the gyro bias) is used.
  json broken = json::parse(read_text(file.string()));
  broken["mag_calibration"]["covariance"] = json::array({json::array({1.0})});
  write_text(file.string(), broken.dump(2));
  {
    MagStateRun run(dir, "mismatched", {"--state-dir", state});
    const json a = run.client->next_of("ATT");
    ASSERT_TRUE(a.is_object());
    EXPECT_EQ(a.value("imud_mag_calibration", ""), "learning") << a.dump();
    const std::string log = run.imud->log();
    EXPECT_NE(log.find("state file " + file.string() + ": ignoring mag_calibration.covariance: expected 8 rows of 8"),
              std::string::npos)
        << log;
    EXPECT_NE(log.find("state restored from " + file.string() + " (gyro bias ["), std::string::npos) << log;
    run.stop();
  }
  // Its clean stop wrote the file again: what it learnt in its own second or so, or nothing.
  const json after = json::parse(read_text(only_file(state).string()));
  EXPECT_TRUE(after.contains("gyro_bias_sensor_rad_s")) << after.dump();
  if (after.contains("mag_calibration")) {
    EXPECT_EQ(after["mag_calibration"]["covariance"].size(), 8u);
  }
}

}  // namespace
}  // namespace imud::e2e
