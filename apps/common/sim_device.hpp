// The virtual SEA's device limits from its config (configs/sim.json's "device" block over the plant's
// defaults), the one mapping for sea-sim on a PTY and --port sim in sea-chirp and sea-run, so both behave alike.
#pragma once

#include "sea/io/plant_config_json.hpp"
#include "sea/sim/virtual_sea.hpp"

namespace sea::apps {

inline device::DeviceConfig sim_device_config(const io::SimConfig& c) {
  return sim::device_config_with_limits(c.plant, c.device.u_max, c.device.y_max, c.device.watchdog_ms,
                                        c.device.max_sample_rate_hz);
}

}  // namespace sea::apps
