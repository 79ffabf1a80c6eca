// encode / decode / validate of ControllerParams (declared in controller.hpp).
#include <cmath>

#include "sea/device/controller.hpp"
#include "sea/device/controller_sos.hpp"
#include "sea/device/controller_stability.hpp"
#include "sea/device/wire_bytes.hpp"

namespace sea::device {
namespace {

constexpr uint8_t kMagic0 = 'S';
constexpr uint8_t kMagic1 = 'C';

void put_filter(WireWriter& w, const SosFilter& f) {
  w.u8(f.n_sections);
  for (const auto& s : f.sections) {
    w.f32(s.b0);
    w.f32(s.b1);
    w.f32(s.b2);
    w.f32(s.a1);
    w.f32(s.a2);
  }
}

void get_filter(WireReader& r, SosFilter* f) {
  f->n_sections = r.u8();
  for (auto& s : f->sections) {
    s.b0 = r.f32();
    s.b1 = r.f32();
    s.b2 = r.f32();
    s.a1 = r.f32();
    s.a2 = r.f32();
  }
}

bool finite(float v) { return std::isfinite(v); }

template <size_t N>
bool finite(const std::array<float, N>& a) {
  for (float v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool finite(const SosFilter& f) {
  for (const auto& s : f.sections) {
    if (!finite(s.b0) || !finite(s.b1) || !finite(s.b2) || !finite(s.a1) || !finite(s.a2)) return false;
  }
  return true;
}

bool filter_ok(const SosFilter& f) {
  if (f.n_sections < 1 || f.n_sections > kMaxSections) return false;
  for (int i = 0; i < f.n_sections; ++i) {
    if (!sos_stable(f.sections[static_cast<size_t>(i)])) return false;
  }
  return true;
}

}  // namespace

const char* to_string(ParamError e) {
  switch (e) {
    case ParamError::kOk: return "ok";
    case ParamError::kBadLength: return "bad length";
    case ParamError::kBadMagic: return "not a controller parameter blob";
    case ParamError::kBadVersion: return "unsupported parameter schema version";
    case ParamError::kBadEnum: return "enum or flag out of range";
    case ParamError::kNonFinite: return "non-finite value";
    case ParamError::kBadOrder: return "plant order out of range";
    case ParamError::kUnsupportedRate: return "unsupported sample rate";
    case ParamError::kUnstableLoop: return "discrete nominal loop not stable";
    case ParamError::kUnstableObserver: return "observer not stable";
    case ParamError::kBadFilter: return "bad DOB filter";
    case ParamError::kBadGain: return "bad gain";
    case ParamError::kBadLimits: return "bad limits";
    case ParamError::kNotMeasurable: return "state estimate not realizable from y";
  }
  return "unknown";
}

size_t encode(const ControllerParams& p, uint8_t* buf, size_t cap) {
  if (buf == nullptr || cap < kParamBytes) return 0;
  WireWriter w(buf, cap);
  w.u8(kMagic0);
  w.u8(kMagic1);
  w.u16(kParamSchemaVersion);
  w.u8(p.order);
  w.u32(p.sample_rate_hz);
  for (const auto& row : p.a_d) {
    for (float v : row) w.f32(v);
  }
  for (const auto* arr : {&p.b_d, &p.c, &p.k, &p.observer_l, &p.s_weight}) {
    for (float v : *arr) w.f32(v);
  }
  w.f32(p.feedforward);
  w.u8(static_cast<uint8_t>(p.estimator));
  w.f32(p.deriv_pole);
  w.u8(p.ismc_enabled ? 1 : 0);
  w.u8(static_cast<uint8_t>(p.switching));
  w.f32(p.boundary_layer);
  w.u8(static_cast<uint8_t>(p.dmax_policy));
  w.f32(p.d_max);
  w.f32(p.dob_ratio);
  w.f32(p.d_floor);
  w.u8(p.dob_enabled ? 1 : 0);
  put_filter(w, p.q_u);
  put_filter(w, p.q_over_pn);
  w.f32(p.u_max);
  w.f32(p.y_max);
  return w.size();
}

ParamError decode(const uint8_t* buf, size_t n, ControllerParams* out) {
  if (buf == nullptr || out == nullptr || n != kParamBytes) return ParamError::kBadLength;
  WireReader r(buf, n);
  if (r.u8() != kMagic0 || r.u8() != kMagic1) return ParamError::kBadMagic;
  if (r.u16() != kParamSchemaVersion) return ParamError::kBadVersion;
  ControllerParams p;
  p.order = r.u8();
  p.sample_rate_hz = r.u32();
  for (auto& row : p.a_d) {
    for (float& v : row) v = r.f32();
  }
  for (auto* arr : {&p.b_d, &p.c, &p.k, &p.observer_l, &p.s_weight}) {
    for (float& v : *arr) v = r.f32();
  }
  p.feedforward = r.f32();
  const uint8_t estimator = r.u8();
  p.deriv_pole = r.f32();
  const uint8_t ismc = r.u8();
  const uint8_t switching = r.u8();
  p.boundary_layer = r.f32();
  const uint8_t policy = r.u8();
  p.d_max = r.f32();
  p.dob_ratio = r.f32();
  p.d_floor = r.f32();
  const uint8_t dob = r.u8();
  get_filter(r, &p.q_u);
  get_filter(r, &p.q_over_pn);
  p.u_max = r.f32();
  p.y_max = r.f32();
  if (estimator > 2 || ismc > 1 || switching > 2 || policy > 1 || dob > 1) return ParamError::kBadEnum;
  p.estimator = static_cast<Estimator>(estimator);
  p.ismc_enabled = ismc == 1;
  p.switching = static_cast<Switching>(switching);
  p.dmax_policy = static_cast<DmaxPolicy>(policy);
  p.dob_enabled = dob == 1;
  *out = p;
  return ParamError::kOk;
}

ParamError validate(const ControllerParams& p) {
  if (p.order < 1 || p.order > kMaxOrder) return ParamError::kBadOrder;
  const int n = p.order;
  if (static_cast<uint8_t>(p.estimator) > 2 || static_cast<uint8_t>(p.switching) > 2 ||
      static_cast<uint8_t>(p.dmax_policy) > 1) {
    return ParamError::kBadEnum;
  }
  for (const auto& row : p.a_d) {
    if (!finite(row)) return ParamError::kNonFinite;
  }
  if (!finite(p.b_d) || !finite(p.c) || !finite(p.k) || !finite(p.observer_l) || !finite(p.s_weight) ||
      !finite(p.feedforward) || !finite(p.deriv_pole) || !finite(p.boundary_layer) || !finite(p.d_max) ||
      !finite(p.dob_ratio) || !finite(p.d_floor) || !finite(p.q_u) || !finite(p.q_over_pn) || !finite(p.u_max) ||
      !finite(p.y_max)) {
    return ParamError::kNonFinite;
  }
  if (p.sample_rate_hz < kMinSampleRateHz || p.sample_rate_hz > kMaxSampleRateHz) {
    return ParamError::kUnsupportedRate;
  }
  if (!(p.u_max > 0.0f) || !(p.y_max > 0.0f)) return ParamError::kBadLimits;
  if (p.c[0] == 0.0f) return ParamError::kNotMeasurable;

  SmallMatrix loop{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const size_t ii = static_cast<size_t>(i);
      const size_t jj = static_cast<size_t>(j);
      loop[ii][jj] = static_cast<double>(p.a_d[ii][jj]) + static_cast<double>(p.b_d[ii]) * static_cast<double>(p.k[jj]);
    }
  }
  if (!matrix_schur_stable(loop, n)) return ParamError::kUnstableLoop;

  switch (p.estimator) {
    case Estimator::kFullState: return ParamError::kNotMeasurable;
    case Estimator::kFilteredDerivative:
      if (n != 2) return ParamError::kNotMeasurable;
      if (!(p.deriv_pole >= 0.0f && p.deriv_pole < 1.0f)) return ParamError::kBadGain;
      break;
    case Estimator::kObserver: {
      // Current-estimator error dynamics: e+ = (I - l c) a_d e.
      SmallMatrix err{};
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          double acc = 0.0;
          for (int l = 0; l < n; ++l) {
            const double ilc = (i == l ? 1.0 : 0.0) - static_cast<double>(p.observer_l[static_cast<size_t>(i)]) *
                                                          static_cast<double>(p.c[static_cast<size_t>(l)]);
            acc += ilc * static_cast<double>(p.a_d[static_cast<size_t>(l)][static_cast<size_t>(j)]);
          }
          err[static_cast<size_t>(i)][static_cast<size_t>(j)] = acc;
        }
      }
      if (!matrix_schur_stable(err, n)) return ParamError::kUnstableObserver;
      break;
    }
  }

  if (p.ismc_enabled) {
    if (p.d_max < 0.0f || p.dob_ratio < 0.0f || p.d_floor < 0.0f) return ParamError::kBadGain;
    if (p.dmax_policy == DmaxPolicy::kFixed && !(p.d_max > 0.0f)) return ParamError::kBadGain;
    if (p.dmax_policy == DmaxPolicy::kDobRatio && (!p.dob_enabled || !(p.dob_ratio > 0.0f))) {
      return ParamError::kBadGain;
    }
    if (p.switching == Switching::kSaturation && !(p.boundary_layer > 0.0f)) return ParamError::kBadGain;
    if (p.switching == Switching::kImplicit) {
      float g = 0.0f;
      for (int i = 0; i < n; ++i) g += p.s_weight[static_cast<size_t>(i)] * p.b_d[static_cast<size_t>(i)];
      if (!(std::fabs(g) > 0.0f)) return ParamError::kBadGain;
    }
  }
  if (p.dob_enabled && (!filter_ok(p.q_u) || !filter_ok(p.q_over_pn))) return ParamError::kBadFilter;
  return ParamError::kOk;
}

}  // namespace sea::device
