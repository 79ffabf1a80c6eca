// The device controller: blob round trip, validate's refusals, sign conventions, preload, saturation and the
// proof that a step allocates nothing.
#include "sea/device/controller.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "sea/device/controller_sos.hpp"
#include "sea/device/controller_stability.hpp"

// Every operator new in this test binary counts, so a test can prove that a call allocated nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace sea::device {
namespace {

// The paper's plant A = [0 1; -49.95 -21.57], B = [0; 1] discretized (ZOH) at 1 kHz by a Taylor series of the
// augmented exponential (converges fast: ||A T|| ~ 0.05).
ControllerParams paper_params() {
  const double t = 1e-3;
  double m[3][3] = {{0, 1, 0}, {-49.95, -21.57, 1}, {0, 0, 0}};
  double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double term[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int k = 1; k < 20; ++k) {
    double next[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int l = 0; l < 3; ++l) next[i][j] += term[i][l] * m[l][j] * t / k;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        term[i][j] = next[i][j];
        e[i][j] += next[i][j];
      }
  }
  ControllerParams p;
  p.order = 2;
  p.sample_rate_hz = 1000;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) p.a_d[i][j] = static_cast<float>(e[i][j]);
    p.b_d[i] = static_cast<float>(e[i][2]);
  }
  p.c = {0.6945f, 0.0f, 0.0f, 0.0f};
  p.k = {29.95f, 12.57f, 0.0f, 0.0f};
  p.feedforward = 28.8f;
  p.estimator = Estimator::kObserver;
  p.observer_l = {0.05f, 2.0f, 0.0f, 0.0f};
  p.ismc_enabled = true;
  p.switching = Switching::kSign;
  p.s_weight = {0.0f, 1.0f, 0.0f, 0.0f};
  p.dmax_policy = DmaxPolicy::kFixed;
  p.d_max = 250.0f;
  p.dob_ratio = 0.15f;
  p.boundary_layer = 0.5f;
  p.dob_enabled = true;
  // A stable low-pass pair standing in for Q (the filters' exact values do not matter to these tests).
  p.q_u.n_sections = 1;
  p.q_u.sections[0] = {0.0f, 0.0005f, 0.0f, -1.95f, 0.9505f};
  p.q_over_pn.n_sections = 1;
  p.q_over_pn.sections[0] = {0.1f, -0.19f, 0.0903f, -1.95f, 0.9505f};
  p.u_max = 1000.0f;
  p.y_max = 10.0f;
  return p;
}

std::vector<uint8_t> blob(const ControllerParams& p) {
  std::vector<uint8_t> b(kMaxParamBytes);
  b.resize(encode(p, b.data(), b.size()));
  return b;
}

TEST(ControllerParams, PaperParametersValidate) { EXPECT_EQ(validate(paper_params()), ParamError::kOk); }

TEST(ControllerParams, EncodeDecodeRoundTripIsBitExact) {
  ControllerParams p = paper_params();
  p.switching = Switching::kImplicit;
  p.dmax_policy = DmaxPolicy::kDobRatio;
  p.d_floor = 12.5f;
  p.q_over_pn.n_sections = 2;
  p.q_over_pn.sections[1] = {1.0f, 0.25f, -0.125f, 0.5f, 0.0625f};
  p.y_max = -0.0f;  // sign of zero must survive
  const std::vector<uint8_t> a = blob(p);
  ASSERT_EQ(a.size(), kParamBytes);
  ControllerParams q;
  ASSERT_EQ(decode(a.data(), a.size(), &q), ParamError::kOk);
  EXPECT_EQ(blob(q), a);
  EXPECT_EQ(q.switching, Switching::kImplicit);
  EXPECT_EQ(q.dmax_policy, DmaxPolicy::kDobRatio);
  EXPECT_EQ(q.d_floor, 12.5f);
  EXPECT_EQ(q.a_d[1][0], p.a_d[1][0]);
  EXPECT_EQ(q.q_over_pn.sections[1].a2, 0.0625f);
  EXPECT_TRUE(std::signbit(q.y_max));
}

TEST(ControllerParams, EncodingIsLittleEndianWithMagicAndVersion) {
  ControllerParams p = paper_params();
  p.sample_rate_hz = 0x01020304;
  const std::vector<uint8_t> a = blob(p);
  EXPECT_EQ(a[0], 'S');
  EXPECT_EQ(a[1], 'C');
  EXPECT_EQ(a[2], static_cast<uint8_t>(kParamSchemaVersion & 0xFF));
  EXPECT_EQ(a[3], static_cast<uint8_t>(kParamSchemaVersion >> 8));
  EXPECT_EQ(a[4], 2);  // order
  EXPECT_EQ(a[5], 0x04);
  EXPECT_EQ(a[8], 0x01);
  // a_d[0][0] follows as binary32 little-endian.
  uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) bits |= static_cast<uint32_t>(a[9 + i]) << (8 * i);
  EXPECT_EQ(bits, std::bit_cast<uint32_t>(p.a_d[0][0]));
}

TEST(ControllerParams, EncodeRefusesASmallBuffer) {
  std::array<uint8_t, kParamBytes - 1> small{};
  EXPECT_EQ(encode(paper_params(), small.data(), small.size()), 0u);
}

TEST(ControllerParams, DecodeRefusesBadLengthMagicVersionAndEnums) {
  std::vector<uint8_t> a = blob(paper_params());
  ControllerParams q;
  EXPECT_EQ(decode(a.data(), a.size() - 1, &q), ParamError::kBadLength);
  auto bad = a;
  bad[0] = 'X';
  EXPECT_EQ(decode(bad.data(), bad.size(), &q), ParamError::kBadMagic);
  bad = a;
  bad[2] = static_cast<uint8_t>(kParamSchemaVersion + 1);
  EXPECT_EQ(decode(bad.data(), bad.size(), &q), ParamError::kBadVersion);
  // The estimator byte follows the header, order, rate, 36 floats and the feedforward.
  bad = a;
  bad[4 + 1 + 4 + 4 * 36 + 4] = 7;
  EXPECT_EQ(decode(bad.data(), bad.size(), &q), ParamError::kBadEnum);
}

TEST(ControllerParams, ValidateRefusesWhatTheDeviceCannotRun) {
  auto expect = [](auto mutate, ParamError want) {
    ControllerParams p = paper_params();
    mutate(p);
    EXPECT_EQ(validate(p), want) << "expected " << to_string(want) << ", got " << to_string(validate(p));
  };
  expect([](ControllerParams& p) { p.order = 0; }, ParamError::kBadOrder);
  expect([](ControllerParams& p) { p.order = kMaxOrder + 1; }, ParamError::kBadOrder);
  expect([](ControllerParams& p) { p.k[1] = std::numeric_limits<float>::quiet_NaN(); }, ParamError::kNonFinite);
  expect([](ControllerParams& p) { p.q_u.sections[0].b1 = INFINITY; }, ParamError::kNonFinite);
  expect([](ControllerParams& p) { p.sample_rate_hz = 10; }, ParamError::kUnsupportedRate);
  expect([](ControllerParams& p) { p.sample_rate_hz = 1000000; }, ParamError::kUnsupportedRate);
  expect([](ControllerParams& p) { p.u_max = 0.0f; }, ParamError::kBadLimits);
  expect([](ControllerParams& p) { p.y_max = -1.0f; }, ParamError::kBadLimits);
  // u0 = K x with K pushing the wrong way: positive feedback on x1 beyond the spring.
  expect([](ControllerParams& p) { p.k[0] = 100.0f; }, ParamError::kUnstableLoop);
  expect([](ControllerParams& p) { p.observer_l = {5.0f, 0.0f, 0.0f, 0.0f}; }, ParamError::kUnstableObserver);
  expect([](ControllerParams& p) { p.estimator = Estimator::kFullState; }, ParamError::kNotMeasurable);
  expect(
      [](ControllerParams& p) {
        p.order = 3;
        p.estimator = Estimator::kFilteredDerivative;
      },
      ParamError::kNotMeasurable);
  expect([](ControllerParams& p) { p.d_max = -1.0f; }, ParamError::kBadGain);
  expect([](ControllerParams& p) { p.d_max = 0.0f; }, ParamError::kBadGain);
  expect(
      [](ControllerParams& p) {
        p.switching = Switching::kSaturation;
        p.boundary_layer = 0.0f;
      },
      ParamError::kBadGain);
  expect(
      [](ControllerParams& p) {
        p.dmax_policy = DmaxPolicy::kDobRatio;
        p.dob_enabled = false;
      },
      ParamError::kBadGain);
  expect([](ControllerParams& p) { p.q_over_pn.sections[0].a2 = 1.0f; }, ParamError::kBadFilter);
  expect([](ControllerParams& p) { p.q_u.n_sections = 0; }, ParamError::kBadFilter);
  expect([](ControllerParams& p) { p.q_u.n_sections = kMaxSections + 1; }, ParamError::kBadFilter);
}

TEST(ControllerStability, SchurCohnAgreesWithKnownRoots) {
  // (z - 0.5)(z + 0.9) = z^2 + 0.4 z - 0.45: stable; (z - 1.1)(z - 0.2): not.
  EXPECT_TRUE(schur_stable({1.0, 0.4, -0.45, 0.0, 0.0}, 2));
  EXPECT_FALSE(schur_stable({1.0, -1.3, 0.22, 0.0, 0.0}, 2));
  SmallMatrix m{};
  m[0][0] = 0.5;
  m[0][1] = 2.0;
  m[1][1] = -0.99;
  const auto c = characteristic_polynomial(m, 2);
  EXPECT_NEAR(c[1], 0.49, 1e-12);
  EXPECT_NEAR(c[2], -0.495, 1e-12);
  EXPECT_TRUE(matrix_schur_stable(m, 2));
  m[1][1] = -1.0;
  EXPECT_FALSE(matrix_schur_stable(m, 2));
}

TEST(ControllerStep, NominalInputIsPlusKxPlusFeedforward) {
  ControllerParams p = paper_params();
  p.ismc_enabled = false;
  p.dob_enabled = false;
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const float x[2] = {0.1f, -0.2f};
  const ControllerOutput out = controller_step_full_state(p, &st, 0.5f, 0.06945f, x);
  EXPECT_FLOAT_EQ(out.u0, 29.95f * 0.1f + 12.57f * -0.2f + 28.8f * 0.5f);
  EXPECT_FLOAT_EQ(out.u, out.u0);
  EXPECT_EQ(out.u_d, 0.0f);
  EXPECT_EQ(out.s2, 0.0f);  // Z(0) = X(0)
}

TEST(ControllerStep, SignLawPushesAgainstS2) {
  ControllerParams p = paper_params();
  p.dob_enabled = false;
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const float x0[2] = {0.0f, 0.0f};
  controller_step_full_state(p, &st, 0.0f, 0.0f, x0);
  // x2 rose above what the nominal model predicts (a positive input disturbance): s2 > 0, u_d = -D_max.
  const float x1[2] = {0.0f, 0.2f};
  const ControllerOutput out = controller_step_full_state(p, &st, 0.0f, 0.0f, x1);
  EXPECT_GT(out.s2, 0.0f);
  EXPECT_EQ(out.u_d, -250.0f);
  EXPECT_FLOAT_EQ(out.u, out.u0 + out.u_d - out.d_e);
}

TEST(ControllerStep, ImplicitLawCancelsS2InOneStepWhenWithinD) {
  ControllerParams p = paper_params();
  p.dob_enabled = false;
  p.switching = Switching::kImplicit;
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const float x0[2] = {0.0f, 0.0f};
  controller_step_full_state(p, &st, 0.0f, 0.0f, x0);
  const float x1[2] = {0.0f, 0.01f};
  const ControllerOutput out = controller_step_full_state(p, &st, 0.0f, 0.0f, x1);
  EXPECT_NEAR(out.u_d, -out.s2 / p.b_d[1], 1e-3f);
  EXPECT_LT(std::fabs(out.u_d), 250.0f);
}

TEST(ControllerStep, SaturatesAndFeedsTheAppliedInputBack) {
  ControllerParams p = paper_params();
  p.ismc_enabled = false;
  p.dob_enabled = false;
  p.u_max = 1.0f;
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const ControllerOutput out = controller_step(p, &st, 10.0f, 0.0f);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.u, 1.0f);
  EXPECT_EQ(st.u, 1.0f);
  controller_set_applied(&st, 0.5f);
  EXPECT_EQ(st.u, 0.5f);
}

TEST(ControllerStep, EnablingAtRestCausesNoTransient) {
  // Plant at rest with a held input u_prev and a constant load d, y at its DC value: the preloaded DOB starts
  // at its steady state d_e = d and the observer at x1 = y / b0, so neither moves.
  ControllerParams p = paper_params();
  p.ismc_enabled = false;
  // DC-consistent filters: Q_d(1) = 1 and (Q_d/P_d)(1) = 1 / P(0) = 49.95 / 0.6945.
  p.q_u.sections[0] = {0.0f, 0.0005f, 0.0f, -1.95f, 0.9505f};
  p.q_over_pn.sections[0] = {0.0005f * 49.95f / 0.6945f, 0.0f, 0.0f, -1.95f, 0.9505f};
  const float u_prev = 3.4695f;
  const float d = 10.0f;  // a load already acting at enable
  const float y = 0.6945f * (u_prev + d) / 49.95f;
  ControllerState st;
  controller_reset(p, &st, y, u_prev);
  const float d0 = st.d_e;
  SosState probe;
  EXPECT_FLOAT_EQ(sos_preload(p.q_u, &probe, 2.0f), 2.0f * 0.0005f / (1.0f - 1.95f + 0.9505f));
  // The first sample after enable sees the same y: estimate and disturbance estimate continue, no jump.
  const ControllerOutput out = controller_step(p, &st, 0.0f, y);
  EXPECT_NEAR(d0, d, 1e-3f);
  EXPECT_NEAR(out.d_e, d, 1e-3f);
  EXPECT_NEAR(st.x[0], y / 0.6945f, 1e-5f);
  EXPECT_NEAR(st.x[1], 0.0f, 1e-5f);
  EXPECT_EQ(out.s2, 0.0f);
}

TEST(ControllerStep, AllocatesNothing) {
  const ControllerParams p = paper_params();
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const long before = g_allocations.load();
  float y = 0.0f;
  for (int k = 0; k < 1000; ++k) {
    const ControllerOutput out = controller_step(p, &st, 0.1f, y);
    y = 0.001f * out.u;
  }
  const float x[2] = {0.0f, 0.0f};
  controller_step_full_state(p, &st, 0.0f, 0.0f, x);
  EXPECT_EQ(g_allocations.load(), before);
}

}  // namespace
}  // namespace sea::device
