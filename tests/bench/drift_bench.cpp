// Sensor drift and the noise-model choice (issue 21): over 30 seeds,
//  - white-noise chirp logs of the paper plant: how often --noise-model auto picks drift (it should not) and how
//    often the step detector reports a step or a drift (its false alarms);
//  - drifting-sensor logs (a random walk 0.03 /sqrt(s), steps +0.3 at 6.3 s and -0.25 at 11.8 s): the DC gain of
//    the chosen (auto) model and of the white model beside it against the truth, and the steps found.
//  - with sea-identify's defaults (no --noise-model given: auto), the linear logs of identify_monte_carlo (60 s
//    chirps, white noise, its three cases and seeds 1000...): how often drift is chosen and how often friction is
//    (aim: at most 1 of 30 each), and how often the drift model was fitted at all (the screen let it through);
//  - the drifting logs with the defaults (the same, no --noise-model given).
// Run: build/ci/tests/bench/drift_bench [seeds]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../identify/drift_data.hpp"
#include "sea/identify/identify.hpp"

using namespace sea::identify;
using namespace sea::identify::testing;

namespace {

// identify_monte_carlo's three cases with the defaults: drift and friction choices over `seeds` runs.
void linear_choices(int seeds) {
  struct Case {
    const char* name;
    double y_offset, cut_s;
  };
  for (const Case cs : {Case{"first-sample", 0.0, 0.0}, Case{"level", 3.7, 0.0}, Case{"mid-motion", 3.7, 2.0}}) {
    ChirpLog c;
    c.settle_s = 0.0;
    c.duration_s = 60.0 + cs.cut_s;
    c.y_offset = cs.y_offset;
    const auto n_cut = static_cast<std::size_t>(std::lround(cs.cut_s * c.sample_rate_hz));
    int ok = 0, drift = 0, friction = 0, compared = 0;
    for (int r = 0; r < seeds; ++r) {
      c.seed = 1000u + static_cast<unsigned>(r);
      const auto res = identify(drop_first(make_chirp_log(paper_plant(), c), n_cut, true), nullptr, IdentifyOptions{});
      if (!res) continue;
      ++ok;
      if (res->noise_model == NoiseModel::kDrift) ++drift;
      if (res->friction.fit) ++friction;
      if (res->other_fit) ++compared;
      if (res->noise_model == NoiseModel::kDrift || res->other_fit) {
        std::printf("  %s seed %d: %s\n", cs.name, r, res->noise_model_note.c_str());
      }
    }
    std::printf("linear %s (defaults): %d fitted, drift chosen %d, friction chosen %d, drift model fitted %d\n",
                cs.name, ok, drift, friction, compared);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 30;
  linear_choices(seeds);
  const double truth = paper::kB0 / paper::kA0;
  const IdentifyOptions o;  // the defaults: --noise-model auto
  int white_drift = 0, white_found = 0, white_ok = 0;
  for (int s = 0; s < seeds; ++s) {
    ChirpLog c;
    c.duration_s = 20.0;
    c.seed = 100u + static_cast<unsigned>(s);
    auto r = identify(make_chirp_log(paper_plant(), c), nullptr, o);
    if (!r) continue;
    ++white_ok;
    if (r->noise_model == NoiseModel::kDrift) ++white_drift;
    if (r->drift && r->drift->found()) {
      ++white_found;
      std::printf("white seed %d: %s\n", s, r->drift->text().c_str());
    }
  }
  std::printf("white-noise logs: %d fitted, drift chosen %d, steps/drift reported %d\n", white_ok, white_drift,
              white_found);
  int ok = 0, drift_chosen = 0, within5 = 0, white_within5 = 0, both_steps = 0, white_negative = 0, sign_warned = 0;
  double se_auto = 0.0, se_white = 0.0;
  for (int s = 0; s < seeds; ++s) {
    auto r = identify(drifting_paper_log(200u + static_cast<unsigned>(s)), nullptr, o);
    if (!r) {
      std::printf("seed %d: %s\n", s, r.error().message.c_str());
      continue;
    }
    ++ok;
    const double g = r->fit.tf.dc_gain();
    const double gw = r->noise_model == NoiseModel::kDrift && r->other_fit ? r->other_fit->tf.dc_gain() : g;
    if (r->noise_model == NoiseModel::kDrift) ++drift_chosen;
    if (gw < 0.0) ++white_negative;
    if (r->dc_gain_sign_differs) ++sign_warned;
    if (std::abs(g / truth - 1.0) < 0.05) ++within5;
    if (std::abs(gw / truth - 1.0) < 0.05) ++white_within5;
    se_auto += (g / truth - 1.0) * (g / truth - 1.0);
    se_white += (gw / truth - 1.0) * (gw / truth - 1.0);
    int hits = 0;
    if (r->drift) {
      for (const auto& st : r->drift->steps) {
        if (std::abs(st.time_s + r->estimation.data.t0_s - 6.3) < 0.1 && std::abs(st.height - 0.3) < 0.1) ++hits;
        if (std::abs(st.time_s + r->estimation.data.t0_s - 11.8) < 0.1 && std::abs(st.height + 0.25) < 0.1) ++hits;
      }
    }
    if (hits == 2) ++both_steps;
    if (s < 3 || std::abs(g / truth - 1.0) >= 0.05) {
      std::printf("seed %d: auto %s DC %.5g (%+.2f %%), white DC %.5g (%+.2f %%), delay %d, c %s; %s\n", s,
                  noise_model_name(r->noise_model), g, 100 * (g / truth - 1), gw, 100 * (gw / truth - 1),
                  r->fit.delay_samples, r->noise_model_note.c_str(),
                  r->drift ? r->drift->text(r->estimation.data.t0_s).c_str() : "-");
    }
  }
  std::printf(
      "drifting logs: %d fitted, drift chosen %d; DC gain within 5 %%: auto %d, white %d; RMS rel. error auto %.2f %%, "
      "white %.2f %%; white DC gain negative %d (sign warning given %d); both steps found %d (truth DC %.5g)\n",
      ok, drift_chosen, within5, white_within5, 100 * std::sqrt(se_auto / std::max(ok, 1)),
      100 * std::sqrt(se_white / std::max(ok, 1)), white_negative, sign_warned, both_steps, truth);
  return 0;
}
