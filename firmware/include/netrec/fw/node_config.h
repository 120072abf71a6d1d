// Fixed configuration of the sensor node (Zephyr style: config apart from runtime state).
// Defaults are the flight configuration documented in docs/SENSOR_NODE.md.
#pragma once

#include <cstdint>

namespace netrec::fw {

struct NodeConfig {
  uint8_t node_id = 1;  // 1..15, the low nibble of every CAN id of this node
  // ADS1220: PGA gain 128, turbo mode 2000 SPS, continuous conversion, ratiometric reference
  // (REFP0/REFN0 = excitation) so codes are proportional to mV/V.
  uint8_t adc_gain = 128;
  uint32_t adc_rate_sps = 2000;
  // Output decimation of the anti-alias filter: tension frames at adc_rate_sps / decimation.
  uint8_t decimation = 2;
  // Encoders are read every encoder_period_us (both, one after the other); one GimbalAngles
  // frame per period.
  uint32_t encoder_period_us = 4000;
  // MLX90316 needs >= ~140 us between the 0xAA 0xFF start and reading the answer.
  uint32_t encoder_wait_us = 150;
  uint32_t heartbeat_period_us = 100000;
  // |filtered code| above this raises the overload bit (set from the load cell's rated
  // capacity, e.g. 120 % of 2 mV/V at gain 128 = 0.0024 * 128 * 2^23 = 2.58e6 counts).
  int32_t overload_code = 2577000;
  // No DRDY for this long = ADC timeout (status bit + error counter).
  uint32_t adc_timeout_us = 5000;
  // While the ADC does not answer its configuration read-back, retry init this often.
  uint32_t adc_retry_period_us = 1000000;
  // Tare averages this many filtered samples unless the command gives a count.
  uint16_t tare_samples_default = 64;
};

}  // namespace netrec::fw
