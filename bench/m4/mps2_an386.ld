/* QEMU's mps2-an386 (Cortex-M4 with FPU): 4 MB ZBT SRAM at 0 holds code and constants (it plays
   the flash), 4 MB SSRAM at 0x20000000 holds data and the stack. QEMU loads the ELF as linked, so
   .data needs no copy from flash; .bss is zeroed by the startup code all the same. */
ENTRY(reset_handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
SECTIONS
{
  .text : { KEEP(*(.vectors)) *(.text .text.*) *(.rodata .rodata.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  .data : { *(.data .data.*) } > RAM
  .bss (NOLOAD) : { __bss_start = .; *(.bss .bss.* COMMON) . = ALIGN(4); __bss_end = .; } > RAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
}
