/* Linker script for the qemu Arm MPS2 FPGA images mps2-an385 (Cortex-M3) and mps2-an386 (Cortex-M4).
 * Both have the same memory map (QEMU hw/arm/mps2.c, Arm AN385/AN386):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MB: code memory, holds the vector table (VTOR resets to 0)
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2/3, 4 MB: data
 * qemu -kernel loads the ELF's load (LMA) images; Reset_Handler (startup.c) copies .data and zeroes .bss.
 *
 * The controller's code is grouped so that a qemu plugin can count the instructions executed in it:
 *   [__dmc_fw_tick_text_start, __dmc_fw_tick_text_end)  .text* of joint_controller (the tick path)
 *   [__dmc_fw_text_start,      __dmc_fw_text_end)       .text* of joint_controller and protocol
 * The patterns match the object file names (joint_controller.c.obj, protocol.o, ...), not directories. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector :
  {
    KEEP(*(.isr_vector))
  } > CODE

  .text :
  {
    . = ALIGN(4);
    __dmc_fw_text_start = .;
    __dmc_fw_tick_text_start = .;
    *joint_controller.*(.text .text.*)
    __dmc_fw_tick_text_end = .;
    *protocol.*(.text .text.*)
    __dmc_fw_text_end = .;
    . = ALIGN(4);
    __dmc_fw_rodata_start = .;
    *joint_controller.*(.rodata .rodata.*)
    *protocol.*(.rodata .rodata.*)
    __dmc_fw_rodata_end = .;
    *(.text .text.*)
    *(.rodata .rodata.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    . = ALIGN(4);
  } > CODE

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > CODE
  __data_load_start = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* Full-descending stack from the top of SSRAM2/3 (8-byte aligned, AAPCS). */
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_size_min = 16K;
  ASSERT(__bss_end + __stack_size_min <= __stack_top, "mps2.ld: no room left for the stack")

  /DISCARD/ : { *(.note.GNU-stack) *(.comment) *(.ARM.attributes.discard) }
}
