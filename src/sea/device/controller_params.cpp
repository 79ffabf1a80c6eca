// validate() and the names of ParamError (controller_params.hpp).
#include "sea/device/controller_params.hpp"

#include <cmath>
#include <concepts>
#include <string_view>

#include "sea/device/controller_sos.hpp"
#include "sea/device/controller_stability.hpp"

namespace sea::device {
namespace {

// True while every float field visited is finite.
struct AllFinite {
  bool ok = true;
  template <class T>
  void operator()(std::string_view, const T& f, Range = {}) {
    check(f);
  }

 private:
  template <class T>
  void check(const T& f) {
    if constexpr (std::same_as<T, float>) {
      if (!std::isfinite(f)) ok = false;
    } else if constexpr (WireArray<T>) {
      for (const auto& e : f) check(e);
    } else if constexpr (!WireScalar<T>) {
      visit_fields(*this, f);
    }
  }
};

bool filter_ok(const SosFilter& f) {
  if (f.n_sections < 1 || f.n_sections > kMaxSections) return false;
  for (int i = 0; i < f.n_sections; ++i) {
    if (!sos_stable(f.sections[static_cast<size_t>(i)])) return false;
  }
  return true;
}

}  // namespace

ParamError validate(const ControllerParams& p) {
  if (p.order < 1 || p.order > kMaxOrder) return ParamError::kBadOrder;
  const int n = p.order;
  if (static_cast<uint8_t>(p.estimator) > enum_max(p.estimator) ||
      static_cast<uint8_t>(p.switching) > enum_max(p.switching) ||
      static_cast<uint8_t>(p.dmax_policy) > enum_max(p.dmax_policy)) {
    return ParamError::kBadEnum;
  }
  AllFinite finite;
  visit_fields(finite, p);
  if (!finite.ok) return ParamError::kNonFinite;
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
    case Estimator::kKalmanEso: {
      if (p.dob_enabled) return ParamError::kEstimatorConflict;
      // Augmented error dynamics e+ = (I - L_a c_a) A_a e, A_a = [[a_d, b_d], [0, 1]], c_a = [c, 0],
      // L_a = [observer_l; eso_l_d].
      const int na = n + 1;
      SmallMatrix aa{};
      for (int i = 0; i < n; ++i) {
        const size_t ii = static_cast<size_t>(i);
        for (int j = 0; j < n; ++j)
          aa[ii][static_cast<size_t>(j)] = static_cast<double>(p.a_d[ii][static_cast<size_t>(j)]);
        aa[ii][static_cast<size_t>(n)] = static_cast<double>(p.b_d[ii]);
      }
      aa[static_cast<size_t>(n)][static_cast<size_t>(n)] = 1.0;
      std::array<double, kMaxMatrixOrder> la{};
      std::array<double, kMaxMatrixOrder> ca{};
      for (int i = 0; i < n; ++i) {
        la[static_cast<size_t>(i)] = static_cast<double>(p.observer_l[static_cast<size_t>(i)]);
        ca[static_cast<size_t>(i)] = static_cast<double>(p.c[static_cast<size_t>(i)]);
      }
      la[static_cast<size_t>(n)] = static_cast<double>(p.eso_l_d);
      SmallMatrix err{};
      for (int i = 0; i < na; ++i) {
        for (int j = 0; j < na; ++j) {
          double acc = 0.0;
          for (int l = 0; l < na; ++l) {
            const double ilc = (i == l ? 1.0 : 0.0) - la[static_cast<size_t>(i)] * ca[static_cast<size_t>(l)];
            acc += ilc * aa[static_cast<size_t>(l)][static_cast<size_t>(j)];
          }
          err[static_cast<size_t>(i)][static_cast<size_t>(j)] = acc;
        }
      }
      if (!matrix_schur_stable(err, na)) return ParamError::kUnstableObserver;
      break;
    }
  }
  if (p.glr_enabled) {
    if (p.estimator != Estimator::kKalmanEso) return ParamError::kEstimatorConflict;
    if (p.glr_window < 2 || p.glr_window > kMaxGlrWindow || p.glr_min_onset < 1 || p.glr_min_onset >= p.glr_window ||
        !(p.glr_threshold >= kMinGlrThreshold) || !(p.glr_innovation_var > 0.0f) || !(p.glr_min_size >= 0.0f)) {
      return ParamError::kBadDetector;
    }
  }

  if (p.ismc_enabled) {
    if (p.d_max < 0.0f || p.dob_ratio < 0.0f || p.d_floor < 0.0f) return ParamError::kBadGain;
    if (p.dmax_policy == DmaxPolicy::kFixed && !(p.d_max > 0.0f)) return ParamError::kBadGain;
    const bool estimates_d = p.dob_enabled || p.estimator == Estimator::kKalmanEso;
    if (p.dmax_policy == DmaxPolicy::kDobRatio && (!estimates_d || !(p.dob_ratio > 0.0f))) {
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
  if (p.coulomb_positive < 0.0f || p.coulomb_negative < 0.0f) return ParamError::kBadGain;
  if (p.coulomb_positive > 0.0f || p.coulomb_negative > 0.0f) {
    if (n < 2) return ParamError::kNotMeasurable;
    if (!(p.friction_band > 0.0f)) return ParamError::kBadGain;
  }
  return ParamError::kOk;
}

}  // namespace sea::device
