/* Number formatting for the driver on both platforms (no printf: newlib's would cost flash and
   the M4 build links nothing it does not need), and the instruction-counter calibration. */
#include <string.h>

#include "m4_platform.h"

void emit_hex32(uint32_t v) {
  char s[10];
  for (int i = 0; i < 8; i++) s[i] = "0123456789abcdef"[(v >> (28 - 4 * i)) & 15u];
  s[8] = ' ';
  s[9] = 0;
  emit(s);
}

void emit_u32(uint32_t v) {
  char s[12];
  int i = 11;
  s[i] = 0;
  s[--i] = ' ';
  do {
    s[--i] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v);
  emit(s + i);
}

/* the exact value, as its bit pattern */
void emit_f32_bits(float x) {
  uint32_t u;
  memcpy(&u, &x, sizeof u);
  emit_hex32(u);
}

#if defined(__arm__)
/* n iterations of exactly two instructions (subs, bne) */
__attribute__((noinline)) static void two_per_iteration(uint32_t n) {
  __asm__ __volatile__("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}
#else
static void two_per_iteration(uint32_t n) { (void)n; }
#endif

/* "calibration N1 T1 N2 T2": ticks for N1 and N2 iterations of the two-instruction loop, so that
   instructions per tick = 2 (N2 - N1) / (T2 - T1), whatever the board's clock */
void emit_calibration(void) {
  static const uint32_t n[2] = {16000u, 64000u};
  emit("calibration ");
  for (int i = 0; i < 2; i++) {
    ticks_start();
    two_per_iteration(n[i]);
    uint32_t t = ticks_elapsed();
    emit_u32(n[i]);
    emit_u32(t);
  }
  emit("\n");
}
