#include "bench.hpp"

#include "regs.hpp"
#include "sea/device/chirp.hpp"
#include "sea/device/reference.hpp"

namespace fw {
namespace {

using reg::at;

struct Part {
  uint32_t worst = 0;
  uint64_t sum = 0;
  void add(uint32_t v) {
    if (v > worst) worst = v;
    sum += v;
  }
};

struct Activity {
  uint32_t ticks = 0;
  Part compute, encode, device, hal;
};

// Timestamps of the tick in progress (TIM5 counts).
uint32_t g_tick_start = 0;
uint32_t g_read_in = 0, g_read_out = 0, g_write_in = 0, g_write_out = 0, g_tx_in = 0, g_tx_out = 0;
uint32_t g_hal = 0;  // counts spent inside the Hal during this tick
bool g_read = false, g_write = false, g_tx = false;
Activity g_act;
// Counts per 4096 instructions (calibration), and the fixed cost of one timestamp pair.
uint32_t g_counts_per_4096 = 1;
uint32_t g_overhead = 0;

void semihost_write0(const char* s) {
  register uint32_t r0 asm("r0") = 0x04;  // SYS_WRITE0
  register const char* r1 asm("r1") = s;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}

char* put_u32(char* p, uint32_t v) {
  char tmp[10];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) *p++ = tmp[--n];
  return p;
}

char* put_str(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}

uint32_t to_instructions(uint64_t counts) {
  return static_cast<uint32_t>((counts * 4096u + g_counts_per_4096 / 2) / g_counts_per_4096);
}

void report(const char* name, const Activity& a) {
  char line[256];
  char* p = put_str(line, "bench: ");
  p = put_str(p, name);
  p = put_str(p, " ticks ");
  p = put_u32(p, a.ticks);
  const char* names[] = {" compute", " encode", " device", " hal"};
  const Part* parts[] = {&a.compute, &a.encode, &a.device, &a.hal};
  for (int i = 0; i < 4; ++i) {
    p = put_str(p, names[i]);
    p = put_str(p, " worst ");
    p = put_u32(p, to_instructions(parts[i]->worst));
    p = put_str(p, " mean ");
    p = put_u32(p, a.ticks ? to_instructions(parts[i]->sum / a.ticks) : 0);
  }
  p = put_str(p, " (instructions)\n");
  *p = 0;
  semihost_write0(line);
}

// The device core's per-sample generators alone, at positions across a long activity: the chirp of a 60 s
// sweep (sea-chirp's CHIRP state) and the run references (a step, a sine, a chirp: what tick_running calls).
// All in integer and float (chirp.hpp's SweepPhase); the figures are the worst over the samples priced.
void price_generators() {
  sea::device::ChirpParams p;
  p.f0_hz = 0.1f;
  p.f1_hz = 20.0f;
  p.duration_s = 60.0f;
  p.amplitude = 200.0f;
  p.fade_s = 1.0f;
  p.settle_s = 1.0f;
  const sea::device::ChirpGenerator gen(p);
  sea::device::ReferenceParams step;
  step.kind = sea::device::ReferenceKind::kStep;
  step.amplitude = 1.0f;
  step.start_s = 0.2f;
  sea::device::ReferenceParams sine = step;
  sine.kind = sea::device::ReferenceKind::kSine;
  sine.frequency_hz = 2.0f;
  sea::device::ReferenceParams chirp = step;
  chirp.kind = sea::device::ReferenceKind::kChirp;
  chirp.frequency_hz = 0.5f;
  chirp.frequency_end_hz = 5.0f;
  chirp.sweep_s = 4.0f;
  const sea::device::ReferenceGenerator gens[] = {{step, 1000}, {sine, 1000}, {chirp, 1000}};
  const sea::device::ReferenceTable table{};
  uint32_t worst_chirp = 0;
  uint32_t worst_ref[3] = {0, 0, 0};
  for (uint32_t k = 0; k < 61000; k += 997) {
    // The empty asm statements pin the computation between the two timer reads (it has no side
    // effect the compiler would otherwise keep in place).
    uint32_t k1 = k;
    const uint32_t a = bench_now();
    __asm volatile("" : "+r"(k1));
    const float u = gen.value(k1);
    __asm volatile("" ::"t"(u));
    const uint32_t b = bench_now();
    if (b - a > worst_chirp) worst_chirp = b - a;
    for (int i = 0; i < 3; ++i) {
      const uint32_t c = bench_now();
      __asm volatile("" : "+r"(k1));
      const float r = gens[i].value(k1, table);
      __asm volatile("" ::"t"(r));
      const uint32_t d = bench_now();
      if (d - c > worst_ref[i]) worst_ref[i] = d - c;
    }
  }
  char line[200];
  char* q = put_str(line, "bench: run reference (fixed-point phase), worst: step ");
  q = put_u32(q, to_instructions(worst_ref[0]));
  q = put_str(q, ", sine ");
  q = put_u32(q, to_instructions(worst_ref[1]));
  q = put_str(q, ", chirp ");
  q = put_u32(q, to_instructions(worst_ref[2]));
  q = put_str(q, " (instructions)\n");
  *q = 0;
  semihost_write0(line);
  q = put_str(line, "bench: chirp sample (60 s sweep, fixed-point phase) worst ");
  q = put_u32(q, to_instructions(worst_chirp));
  q = put_str(q, " (instructions)\n");
  *q = 0;
  semihost_write0(line);
}

}  // namespace

uint32_t bench_now() { return at(reg::kTim5 + reg::kTimCnt); }

void bench_init() {
  at(reg::kTim5 + reg::kTimPsc) = 0;
  at(reg::kTim5 + reg::kTimArr) = 0xFFFFFFFFu;
  at(reg::kTim5 + reg::kTimEgr) = 1;
  at(reg::kTim5 + reg::kTimCr1) = 1;
  // 4096 NOPs between two reads, minus two reads alone.
  const uint32_t a0 = bench_now();
  const uint32_t a1 = bench_now();
  const uint32_t b0 = bench_now();
  __asm volatile(".rept 4096\n nop\n .endr" ::: "memory");
  const uint32_t b1 = bench_now();
  g_overhead = a1 - a0;
  const uint32_t c = (b1 - b0) - g_overhead;
  g_counts_per_4096 = c == 0 ? 1 : c;
  char line[128];
  char* p = put_str(line, "bench: TIM5 counts per 4096 instructions ");
  p = put_u32(p, g_counts_per_4096);
  p = put_str(p, ", timestamp overhead ");
  p = put_u32(p, g_overhead);
  p = put_str(p, " counts\n");
  *p = 0;
  semihost_write0(line);
  price_generators();
}

void bench_mark_read(bool entry) {
  const uint32_t t = bench_now();
  if (entry) {
    g_read_in = t;
  } else {
    g_read_out = t;
    g_read = true;
    g_hal += g_read_out - g_read_in;
  }
}

void bench_mark_write(bool entry) {
  const uint32_t t = bench_now();
  if (entry) {
    g_write_in = t;
  } else {
    g_write_out = t;
    g_write = true;
    g_hal += g_write_out - g_write_in;
  }
}

void bench_mark_transmit(bool entry) {
  const uint32_t t = bench_now();
  if (entry) {
    g_tx_in = t;
  } else {
    if (!g_tx) g_tx = true;  // the first frame of the tick is the telemetry
    g_hal += t - g_tx_in;
    g_tx_out = t;
  }
}

void bench_tick_begin() {
  g_read = g_write = g_tx = false;
  g_hal = 0;
  g_tick_start = bench_now();
}

void bench_tick_end(sea::device::State before, sea::device::State after) {
  const uint32_t end = bench_now();
  using sea::device::State;
  const bool active = before == State::kExciting || before == State::kRunning;
  if (!active) {
    // The activity ended between ticks (STOP): report what it had.
    if (g_act.ticks > 0) {
      report("stopped activity", g_act);
      g_act = Activity{};
    }
    return;
  }
  // A tick that began an activity's first sample right after RUN_START/CHIRP_START is counted too.
  ++g_act.ticks;
  const uint32_t total = end - g_tick_start;
  g_act.device.add(total > g_hal ? total - g_hal : 0);
  g_act.hal.add(g_hal);
  if (g_read && g_write) g_act.compute.add(g_write_in - g_read_out);
  if (g_write && g_tx && g_tx_in - g_write_out < 0x80000000u) g_act.encode.add(g_tx_in - g_write_out);
  if (after != before) {
    report(before == State::kExciting ? "chirp" : "run", g_act);
    g_act = Activity{};
  }
}

}  // namespace fw
