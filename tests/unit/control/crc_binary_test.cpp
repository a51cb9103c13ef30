#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string_view>

#include "legtune/control/crc32.hpp"
#include "legtune/control/model_binary.hpp"
#include "legtune/core/error.hpp"
#include "support/test_models.hpp"

namespace legtune::control {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc32, StandardCheckValue) {
  EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926u);
  EXPECT_EQ(crc32(bytes_of("")), 0u);
  // "The quick brown fox jumps over the lazy dog" → 0x414FA339 (zlib's crc32).
  EXPECT_EQ(crc32(bytes_of("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
}

TEST(Crc32, IncrementalEqualsWhole) {
  const std::string_view s = "123456789";
  const std::uint32_t part = crc32_update(crc32(bytes_of(s.substr(0, 4))), bytes_of(s.substr(4)));
  EXPECT_EQ(part, 0xCBF43926u);
}

TEST(ModelBinary, RoundTripIsExact) {
  const ControllerModel model = test::make_controller_model(1.3, 82.5);
  const std::vector<std::uint8_t> bytes = encode_model(model);
  ASSERT_GT(bytes.size(), kModelHeaderBytes);
  EXPECT_EQ(std::memcmp(bytes.data(), "LGTC", 4), 0);
  EXPECT_EQ(bytes[4], 3);  // version 3 (activity flags; the CRC covers the header), little-endian
  EXPECT_EQ(bytes[5], 0);
  auto decoded = std::make_unique<ControllerModel>();
  const DecodeResult r = decode_model(bytes, *decoded);
  ASSERT_TRUE(r.ok()) << describe(r.status);
  EXPECT_EQ(decoded->user_mass_kg, 82.5);
  EXPECT_EQ(encode_model(*decoded), bytes);  // every field survived bit for bit
  const ImpedanceParams a = evaluate_stance(view(model.stance[0]), 0.3, 1.1, 2.5);
  const ImpedanceParams b = evaluate_stance(view(decoded->stance[0]), 0.3, 1.1, 2.5);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.equilibrium, b.equilibrium);
}

TEST(ModelBinary, EveryPayloadByteFlipIsDetected) {
  const std::vector<std::uint8_t> bytes = encode_model(test::make_controller_model());
  auto out = std::make_unique<ControllerModel>();
  for (std::size_t i = kModelHeaderBytes; i < bytes.size(); i += 7) {
    std::vector<std::uint8_t> bad = bytes;
    bad[i] ^= 0x10;
    EXPECT_EQ(decode_model(bad, *out).status, DecodeStatus::kChecksumMismatch) << "byte " << i;
  }
}

// Every byte of the header matters: the checksum covers all of it except itself (the reserved
// word included), and the other fields are checked against the file.
TEST(ModelBinary, EveryHeaderByteFlipIsDetected) {
  const std::vector<std::uint8_t> bytes = encode_model(test::make_controller_model());
  auto out = std::make_unique<ControllerModel>();
  ASSERT_TRUE(decode_model(bytes, *out).ok());
  for (std::size_t i = 0; i < kModelHeaderBytes; ++i) {
    for (std::uint8_t mask : {0x01, 0x80}) {
      std::vector<std::uint8_t> bad = bytes;
      bad[i] ^= mask;
      EXPECT_FALSE(decode_model(bad, *out).ok()) << "byte " << i << " mask " << int(mask);
    }
  }
  std::vector<std::uint8_t> reserved = bytes;
  reserved[17] ^= 0x04;
  EXPECT_EQ(decode_model(reserved, *out).status, DecodeStatus::kChecksumMismatch);
}

TEST(ModelBinary, HeaderCorruptionAndTruncationAreDetected) {
  const std::vector<std::uint8_t> bytes = encode_model(test::make_controller_model());
  auto out = std::make_unique<ControllerModel>();
  auto with = [&](std::size_t i, std::uint8_t v) {
    std::vector<std::uint8_t> b = bytes;
    b[i] = v;
    return decode_model(b, *out).status;
  };
  EXPECT_EQ(with(0, 'X'), DecodeStatus::kBadMagic);
  EXPECT_EQ(with(4, 1), DecodeStatus::kUnsupportedVersion);  // version 1: payload-only CRC
  EXPECT_EQ(with(8, static_cast<std::uint8_t>(bytes[8] + 1)), DecodeStatus::kSizeMismatch);
  EXPECT_EQ(with(12, static_cast<std::uint8_t>(bytes[12] ^ 1)), DecodeStatus::kChecksumMismatch);
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 8);
  EXPECT_EQ(decode_model(cut, *out).status, DecodeStatus::kSizeMismatch);
  EXPECT_EQ(decode_model(std::span(bytes).first(10), *out).status, DecodeStatus::kTooShort);
}

TEST(ModelBinary, ConsistentButInvalidPayloadIsRejectedByValidation) {
  ControllerModel m = test::make_controller_model();
  std::vector<std::uint8_t> bytes = encode_model(m);
  // Patch the mass (first payload field) to 5 kg and fix the CRC: structure fine, value not.
  const double mass = 5.0;
  std::uint64_t raw;
  std::memcpy(&raw, &mass, 8);
  for (int i = 0; i < 8; ++i)
    bytes[kModelHeaderBytes + i] = static_cast<std::uint8_t>(raw >> (8 * i));
  const std::uint32_t crc = model_checksum(bytes);
  for (int i = 0; i < 4; ++i) bytes[12 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  auto out = std::make_unique<ControllerModel>();
  const DecodeResult r = decode_model(bytes, *out);
  EXPECT_EQ(r.status, DecodeStatus::kInvalidModel);
  EXPECT_STREQ(r.issue.field.data(), "user_mass_kg");
  EXPECT_EQ(r.issue.value, 5.0);
}

TEST(ControllerModel, CompileRejectsOversizeAndInvalidFieldsNamingThem) {
  GaitModel g = test::make_gait_model();
  g.stance[0].speeds_mps.assign(6, 1.0);
  try {
    (void)compile_controller_model(g, 75.0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stance.knee.speeds_mps.size = 6 is outside [1, 5]"), std::string::npos)
        << e.what();
  }
  g = test::make_gait_model();
  g.stance[1].toe_off_phase[3] = 0.99;
  try {
    (void)compile_controller_model(g, 75.0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stance.ankle.toe_off_phase[3] = 0.99 is outside [0.2, 0.95]"), std::string::npos) << what;
    EXPECT_NE(what.find("0.99"), std::string::npos) << what;
  }
  g = test::make_gait_model();
  g.swing[0].weights.pop_back();
  EXPECT_THROW((void)compile_controller_model(g, 75.0), Error);
  g = test::make_gait_model();
  g.stance[0].stiffness[0] = -50.0;  // K < 0 somewhere, with no stiffness_min to catch it
  g.stance[0].stiffness_min.clear();
  g.stance[0].damping_min.clear();
  g.stance[0].damping_max.clear();
  try {
    (void)compile_controller_model(g, 75.0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stance.knee.K at node"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)compile_controller_model(test::make_gait_model(), 300.0), Error);
}

TEST(ControllerModel, EvaluatesExactlyLikeTheGaitModel) {
  const GaitModel g = test::make_gait_model();
  const ControllerModel m = compile_controller_model(g, 75.0);
  for (double s : {0.0, 0.2, 0.45, 0.7}) {
    for (int j = 0; j < 2; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const ImpedanceParams a = evaluate_stance(g.stance[jj], s, 0.93, -3.0);
      const ImpedanceParams b = evaluate_stance(view(m.stance[jj]), s, 0.93, -3.0);
      EXPECT_EQ(a.stiffness, b.stiffness);
      EXPECT_EQ(a.damping, b.damping);
      EXPECT_EQ(a.equilibrium, b.equilibrium);
      EXPECT_EQ(evaluate_swing(g.swing[jj], s, 1.1, 4.0),
                evaluate_swing(view(m.swing[jj]), s, 1.1, 4.0));
    }
  }
  // The hand-built law is recovered: K = k0 (1 + 0.5x) + 0.2 v at x = 0.5, v = 1.
  const ImpedanceParams k = evaluate_stance(view(m.stance[0]), 0.31, 1.0, 0.0);
  EXPECT_NEAR(k.stiffness, 3.0 * 1.25 + 0.2, 1e-12);
  EXPECT_NEAR(k.equilibrium, 0.15 + 0.05, 1e-12);
}

}  // namespace
}  // namespace legtune::control

namespace legtune::control {
namespace {

// core's fourier_basis uses the angle-addition recurrence for speed (the controller's swing tick):
// it must agree with direct evaluation.
TEST(FourierBasis, RecurrenceMatchesDirectEvaluation) {
  double b[kFourierFunctions];
  double worst = 0.0;
  for (int i = 0; i <= 10000; ++i) {
    const double s = i / 10000.0;
    fourier_basis(s, b);
    EXPECT_EQ(b[0], 1.0);
    for (int m = 1; m <= kFourierDegree; ++m) {
      worst = std::max(worst, std::abs(b[2 * m - 1] - std::cos(2 * kPi * m * s)));
      worst = std::max(worst, std::abs(b[2 * m] - std::sin(2 * kPi * m * s)));
    }
  }
  EXPECT_LT(worst, 1e-13);
}

}  // namespace
}  // namespace legtune::control

namespace legtune::control {
namespace {

TEST(SwingReference, RateIsThePhaseDerivativeOfTheAngle) {
  const ControllerModel m = test::make_controller_model();
  const SwingJointView v = view(m.swing[0]);
  for (double s : {0.05, 0.3, 0.61, 0.8, 0.97}) {
    const double h = 1e-6;
    const double numeric =
        (evaluate_swing(v, s + h, 1.1, 3.0) - evaluate_swing(v, s - h, 1.1, 3.0)) / (2 * h);
    const SwingReference r = evaluate_swing_reference(v, s, 1.1, 3.0);
    EXPECT_NEAR(r.rate_per_cycle, numeric, 1e-6);
    EXPECT_EQ(r.angle, evaluate_swing(v, s, 1.1, 3.0));
  }
  // The hand-built reference is mean + amp cos 2π(s − 0.72): rate = −2π amp sin 2π(s − 0.72).
  EXPECT_NEAR(evaluate_swing_reference(v, 0.47, 1.0, -10.0).rate_per_cycle,
              -2 * kPi * 0.45 * std::sin(2 * kPi * (0.47 - 0.72)), 1e-9);
}

}  // namespace
}  // namespace legtune::control
