// Friction compensation in the design: whether the device's feed-forward is on, and the velocity band it keeps
// around zero (device::ControllerParams coulomb_positive, coulomb_negative, friction_band; controller.hpp).
//
// The model's friction (DesignOptions::friction, plant::FrictionLaw in u units, v = y' sign(b0) in y units per
// second: model.json's friction) is put on the device as F_c(sign v) sign(v) of the estimated velocity, the
// Coulomb levels alone: the stiction peak and a Stribeck curve act at and near rest, inside the band, where the
// feed-forward is off and the ESO / DOB and ISMC take them with every other input disturbance.
// The band is kFrictionBandSigmas times the standard deviation of the estimate's v at rest under the sensor noise
// alone (velocity_noise_std: the estimator's error covariance driven by white noise on y), so that noise alone
// does not switch the feed-forward: inside the band it is zero, it ramps to its full level at twice the band.
// It does not simulate (prediction.hpp puts the model's friction on the prediction plants).
#pragma once

#include "sea/base/enum_table.hpp"
#include "sea/device/controller_params.hpp"
#include "sea/plant/friction.hpp"

namespace sea::design {

// auto: on when the model has friction (its Coulomb levels), off otherwise.
enum class FrictionCompensation : uint8_t { kAuto, kOn, kOff };
// Its names, once: the design config's friction_compensation, --friction-compensation, the report.
inline constexpr base::EnumTable<FrictionCompensation, 3> kFrictionCompensationNames{
    {{FrictionCompensation::kAuto, "auto"}, {FrictionCompensation::kOn, "on"}, {FrictionCompensation::kOff, "off"}}};

// The band in standard deviations of the velocity estimate's noise: a 3-sigma excursion happens at 0.27 % of the
// samples at rest, and then moves u by a fraction of F_c only (the ramp).
inline constexpr double kFrictionBandSigmas = 3.0;

// Whether a design with this switch compensates a model with this friction (its Coulomb levels).
bool compensates(FrictionCompensation mode, const plant::FrictionLaw& friction);

// The standard deviation of the estimated velocity v = |c0| x2 (y units per second) at rest with white noise of
// variance measurement_var (y^2) on y, for p's estimator (observer, filtered derivative or Kalman ESO; order >= 2):
// the steady-state covariance of the estimation error under that noise (a discrete Lyapunov equation, solved by
// doubling). 0 for order 1 or the full-state estimator.
double velocity_noise_std(const device::ControllerParams& p, double measurement_var);

// p with the feed-forward of `friction`'s Coulomb levels and the band kFrictionBandSigmas velocity_noise_std(p,
// measurement_var) (p's own estimator, so every controller of the comparison table gets its own band).
device::ControllerParams with_friction_compensation(device::ControllerParams p, const plant::FrictionLaw& friction,
                                                    double measurement_var);

}  // namespace sea::design
