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
// How much of F_c the feed-forward puts on the device (its share) is chosen by simulation (choose_friction_share):
// the feed-forward acts on an estimated velocity that lags the mass, so at every reversal and stop it pushes the
// old way for a few samples, and under a load step it cancels the friction that had damped the excursion. On the
// model's friction plant the share that minimizes the load step's max|e1| plus a reference step's (what the
// compensation is for) is near 0.6 for the paper's loop: it tracks better than full compensation and costs the load
// step less (tests/bench/friction_compensation_figures.cpp has the figures).
#pragma once

#include <vector>

#include "sea/base/enum_table.hpp"
#include "sea/device/controller_params.hpp"
#include "sea/plant/friction.hpp"
#include "sea/plant/plant_config.hpp"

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

// p with the feed-forward of share times `friction`'s Coulomb levels and the band kFrictionBandSigmas
// velocity_noise_std(p, measurement_var) (p's own estimator, so every controller of the comparison table gets its
// own band).
device::ControllerParams with_friction_compensation(device::ControllerParams p, const plant::FrictionLaw& friction,
                                                    double measurement_var, double share = 1.0);

// The shares of the model's Coulomb levels choose_friction_share tries: 0.1, 0.2, ..., 1 (never 0: the
// recommended config compensates a model with friction).
inline constexpr int kFrictionShareSteps = 10;
// Noise seeds per trial (the scenario's seed and the next ones; each trial's figure is their mean, as --tune's).
inline constexpr int kFrictionShareSeeds = 3;

struct FrictionShareTrial {
  double share = 0.0;
  double load_max_e1 = 0.0;   // the stored scenario's true-state max|e1| (x1 units), mean over the seeds
  double track_max_e1 = 0.0;  // the tracking scenario's
  double cost() const { return load_max_e1 + track_max_e1; }
};

struct Design;
struct Scenario;

// The reference step the share is judged on: `stored` without its disturbance, a step of its own reference
// amplitude when it has one, else of a tenth of y_max, from 0.5 s, 3 s long.
Scenario friction_tracking_scenario(const Scenario& stored, double y_max);

// For a design that compensates (Design::friction_compensated; otherwise it returns at once): simulates the selected
// controller with each share of kFrictionShareSteps on `plant` (the nominal prediction plant, which has the model's
// friction) under `stored` (the scenario whose prediction controller.json keeps) and under
// friction_tracking_scenario, keeps the share of least load + tracking max|e1| (the true state's, not the ADC's
// steps; ties to the larger share), and sets d->friction_share, d->friction_trials and d->params' levels (the
// comparison table's rows take the share through variant_params).
void choose_friction_share(Design* d, const plant::PlantConfig& plant, const Scenario& stored);

}  // namespace sea::design
