#include "imud/drivers/hid/sony_calibration.hpp"

#include "imud/drivers/byte_order.hpp"
#include "imud/drivers/hid/crc32.hpp"

#include <numbers>

namespace imud::drivers::hid::sony {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr std::uint8_t kInputCrcSeed = 0xA1;    // Bluetooth HID "DATA | Input" header byte
constexpr std::uint8_t kFeatureCrcSeed = 0xA3;  // Bluetooth HID "DATA | Feature" header byte

double i16(std::span<const std::uint8_t> b, std::size_t at) { return static_cast<double>(read_i16_le(b, at)); }

bool crc_ok(std::span<const std::uint8_t> report, std::uint8_t seed) {
  if (report.size() < 5) return false;
  const std::uint8_t seed_bytes[1] = {seed};
  const std::uint32_t crc = crc32(report.first(report.size() - 4), crc32(seed_bytes));
  return crc == read_u32_le(report, report.size() - 4);
}

}  // namespace

ImuCalibration nominal_calibration() {
  ImuCalibration c;
  for (auto& g : c.gyro) g = {0.0, kDegToRad / kNominalGyroCountsPerDegS};
  for (auto& a : c.accel) a = {0.0, kStandardGravity_m_s2 / kNominalAccelCountsPerG};
  return c;
}

Decoded<ImuCalibration> parse_calibration(std::span<const std::uint8_t> r, CalibrationLayout layout) {
  if (r.size() < kCalibrationReportMinBytes) return DecodeError::truncated;
  ImuCalibration c;
  c.from_device = true;
  // plus/minus offsets per gyro axis (pitch, yaw, roll = x, y, z).
  const std::array<std::pair<std::size_t, std::size_t>, 3> gyro_refs =
      layout == CalibrationLayout::usb
          ? std::array<std::pair<std::size_t, std::size_t>, 3>{{{7, 9}, {11, 13}, {15, 17}}}
          : std::array<std::pair<std::size_t, std::size_t>, 3>{{{7, 13}, {9, 15}, {11, 17}}};
  // Plus and minus are the readings at +speed and −speed deg/s, so the pair spans 2×speed.
  const double speed_2x_deg_s = i16(r, 19) + i16(r, 21);
  if (speed_2x_deg_s == 0.0) return DecodeError::malformed;
  for (std::size_t k = 0; k < 3; ++k) {
    const double range_counts = i16(r, gyro_refs[k].first) - i16(r, gyro_refs[k].second);
    if (range_counts == 0.0) return DecodeError::malformed;
    c.gyro[k] = {i16(r, 1 + 2 * k), speed_2x_deg_s / range_counts * kDegToRad};
  }
  // Plus and minus are the readings at +1 g and −1 g; the bias is their midpoint.
  for (std::size_t k = 0; k < 3; ++k) {
    const double plus = i16(r, 23 + 4 * k), minus = i16(r, 25 + 4 * k);
    const double range_2g_counts = plus - minus;
    if (range_2g_counts == 0.0) return DecodeError::malformed;
    c.accel[k] = {plus - range_2g_counts / 2.0, 2.0 / range_2g_counts * kStandardGravity_m_s2};
  }
  return c;
}

bool bluetooth_feature_crc_ok(std::span<const std::uint8_t> feature_report) { return crc_ok(feature_report, kFeatureCrcSeed); }
bool bluetooth_input_crc_ok(std::span<const std::uint8_t> input_report) { return crc_ok(input_report, kInputCrcSeed); }

}  // namespace imud::drivers::hid::sony
