/* The bare-metal side of bench/cortex_m4.py's driver on QEMU's mps2-an386: vector table, reset
   (zero .bss, enable the FPU, run bench_main, exit), semihosting output, and SysTick as a counter.

   Under `qemu-system-arm -icount shift=0` every guest instruction advances virtual time by 1 ns;
   SysTick, clocked by the processor clock, then counts instructions: one tick per 1e9 / clock-Hz
   instructions (40 on this board's 25 MHz). emit_calibration() (bench_io.c) measures that ratio
   on a loop of known length instead of assuming it. */
#include <stdint.h>

#include "m4_platform.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define ADP_STOPPED_APPLICATION_EXIT 0x20026
#define ADP_STOPPED_RUN_TIME_ERROR 0x20023

extern uint32_t __bss_start, __bss_end, __stack_top;

static int semihost(int op, const void *arg) {
  register int r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ __volatile__("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static char buf[4096];
static unsigned used;

static void flush(void) {
  if (used) {
    buf[used] = 0;
    semihost(SYS_WRITE0, buf);
    used = 0;
  }
}

void emit(const char *s) {
  while (*s) {
    if (used == sizeof buf - 1) flush();
    buf[used++] = *s++;
  }
}

static void stop(int ok) {
  flush();
  /* 32-bit semihosting passes the reason itself; QEMU exits 0 for ApplicationExit, 1 otherwise */
  semihost(SYS_EXIT, (const void *)(uintptr_t)(ok ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUN_TIME_ERROR));
  for (;;) {
  }
}

void ticks_start(void) {
  SYST_CSR = 0;
  SYST_RVR = 0x00FFFFFFu;
  SYST_CVR = 0;            /* any write clears the counter; it reloads on the next tick */
  SYST_CSR = 0x5u;         /* enable, processor clock, no interrupt */
}

uint32_t ticks_elapsed(void) {
  /* counts down from 0xFFFFFF; COUNTFLAG says it went through 0 since the start: wrapped */
  uint32_t now = SYST_CVR & 0x00FFFFFFu;
  if (SYST_CSR & (1u << 16)) return TICKS_WRAPPED;
  return 0x00FFFFFFu - now;
}

int timing_available(void) { return 1; }

void reset_handler(void) {
  for (uint32_t *p = &__bss_start; p < &__bss_end; p++) *p = 0;
  CPACR |= 0xFu << 20;     /* CP10 and CP11 full access: the FPU */
  __asm__ __volatile__("dsb\n\tisb" ::: "memory");
  stop(bench_main() == 0);
}

static void fault_handler(void) {
  emit("fault\n");
  stop(0);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, reset_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, fault_handler, 0, 0, 0, 0, fault_handler, fault_handler, 0,
    fault_handler, fault_handler,
};
