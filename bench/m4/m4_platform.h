/* What the driver that bench/cortex_m4.py generates needs from its platform: text output and an
   instruction counter. m4_runtime.c implements it on QEMU's mps2-an386, host_runtime.c with stdio
   on the host; bench_io.c formats numbers on top of emit(). */
#ifndef M4_PLATFORM_H
#define M4_PLATFORM_H
#include <stdint.h>

void emit(const char *s);
void ticks_start(void);
/* ticks since ticks_start(), or TICKS_WRAPPED if the 24-bit counter could have wrapped */
uint32_t ticks_elapsed(void);
#define TICKS_WRAPPED 0xFFFFFFFFu
int timing_available(void);

/* bench_io.c */
void emit_hex32(uint32_t v);
void emit_u32(uint32_t v);
void emit_f32_bits(float x);
void emit_calibration(void);

/* host_runtime.c only: a double, printed exactly */
void emit_f64(double x);

/* the generated driver */
int bench_main(void);

#endif
