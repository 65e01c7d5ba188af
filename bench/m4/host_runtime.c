/* The host side of the driver that bench/cortex_m4.py generates: the same program, its output on
   stdout, no instruction counter. */
#include <stdio.h>

#include "m4_platform.h"

void emit(const char *s) { fputs(s, stdout); }
void ticks_start(void) {}
uint32_t ticks_elapsed(void) { return 0; }
int timing_available(void) { return 0; }
void emit_f64(double x) { printf("%.17g ", x); }

int main(void) { return bench_main(); }
