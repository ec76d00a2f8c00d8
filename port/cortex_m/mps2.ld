/* Memory map of the Arm MPS2 FPGA images AN386 (Cortex-M4) and AN500 (Cortex-M7), as QEMU's
 * mps2-an386 and mps2-an500 machines model them: 4 MiB of code RAM at 0 (SSRAM1, where the vector
 * table must sit, VTOR = 0 at reset) and 4 MiB of data RAM at 0x20000000 (SSRAM2/3).
 *
 * Besides the usual sections this defines what newlib's rdimon crt0 expects: __bss_start__ and
 * __bss_end__ (it zeroes the range), __end__ (heap start if the debugger reports none), __stack
 * (initial stack if the debugger reports none; also the vector table's initial SP) and, only
 * if librdimon does not, __heap_limit. Both RAMs are loaded by QEMU from the ELF file, so .data is
 * not copied at run time (LMA = VMA). */

ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Least stack left above .bss; the link fails if the image leaves less. */
__min_stack_size = 64K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.* .gnu.linkonce.t.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > CODE

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > CODE
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > CODE
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > CODE
  .eh_frame : { KEEP(*(.eh_frame)) } > CODE

  .data :
  {
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
  } > DATA

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > DATA

  /* Free data RAM: the heap would grow up from here (nothing in sidestep uses one), the stack
   * grows down from the top. */
  . = ALIGN(8);
  __end__ = .;
  PROVIDE(end = .);
  __stack = ORIGIN(DATA) + LENGTH(DATA);
  PROVIDE(__heap_limit = __stack - __min_stack_size);

  ASSERT(__end__ + __min_stack_size <= __stack, "sidestep: less than __min_stack_size of stack left")

  .ARM.attributes 0 : { KEEP(*(.ARM.attributes)) }
}
