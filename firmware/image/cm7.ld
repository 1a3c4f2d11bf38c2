/* cm7.ld - linker script for the pronk Cortex-M image under QEMU (mps2-an500 Cortex-M7,
 * mps2-an386 Cortex-M4).  Both boards: code memory (SSRAM1, used here as "flash") at
 * 0x00000000, data RAM (SSRAM2/3) at 0x20000000.  The sizes below are the LINK limits of
 * the emulated memories; the product budget (512 KiB flash / 128 KiB RAM) is enforced
 * separately by size_report.py against firmware/image/limits.mk, so a too-big image still
 * links and gets a readable size report instead of a linker error. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Main (and only) stack: at the START of RAM, growing down towards the RAM base, so an
 * overflow runs off the bottom of RAM instead of silently into .data/.bss (on silicon that is
 * a bus fault; QEMU 7.2's mps2 reads unassigned memory as zero, so there the painted-stack
 * high-water mark that test-replay checks is the guard).  Size: limits.mk PK_STACK_SIZE. */
PK_STACK_SIZE = DEFINED(PK_STACK_SIZE) ? PK_STACK_SIZE : 0x4000;

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    . = ALIGN(4);
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
    . = ALIGN(4);
  } > FLASH

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + PK_STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  __data_load = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
    __bss_end__ = .;
  } > RAM

  /* No heap: nothing may call malloc (image.mk checks the link).  `end` only satisfies
   * librdimon's _sbrk, which the link carries but nothing calls. */
  . = ALIGN(8);
  PROVIDE(end = .);
  PROVIDE(_end = .);

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
