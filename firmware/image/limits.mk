# firmware/image/limits.mk - THE one place for the image's memory budget.
#
# Target class: an STM32H7/F7-like Cortex-M7 (or M4F) part where the controller gets a
# 512 KiB share of flash and a 128 KiB share of RAM.  size_report.py fails the build
# (`make image`) when the linked image exceeds either, and prints the margins.
#   flash = .isr_vector + .text + .rodata + .ARM.exidx + .init_array + .data (load image)
#   RAM   = .data + .bss + the fixed main stack PK_STACK_SIZE (no heap: nothing may link malloc)
# The stack size is also passed to the linker (cm7.ld) and the replay harness reports the
# measured high-water mark against it (stack painting, tests/timing).
PK_FLASH_LIMIT := 524288
PK_RAM_LIMIT   := 131072
PK_STACK_SIZE  := 16384
