/* startup_cm7.c - reset handler and vector table for the pronk Cortex-M7 (and M4F) image.
 *
 * newlib's crt0 is not used (-nostartfiles): it hangs under QEMU on its semihosting heap
 * query.  Order on reset:
 *   1. enable the FPU (CPACR CP10/CP11 full access), dsb, isb - before ANY float instruction,
 *      so this part is naked assembly: a C prologue compiled with -mfloat-abi=hard may
 *      legally touch s-registers;
 *   2. copy .data from its load address in flash, zero .bss;
 *   3. __libc_init_array() (constructors, none expected); initialise_monitor_handles()
 *      (rdimon's semihosting stdio handles) only with -DPK_NEWLIB_STDIO=1: the harness does
 *      its own semihosting (replay_main.c), and rdimon's syscalls object drags newlib stdio
 *      and malloc into the link (__sinit -> findfp -> _malloc_r -> _sbrk_r);
 *   4. main(), then exit(main's return value); _exit below reports the status to QEMU with
 *      SYS_EXIT_EXTENDED (replacing rdimon's _exit, for the same reason).
 * Faults print one line through semihosting and exit with status 128 + exception number, so
 * a crash in the emulator is a test failure rather than a hang. */
#include <stdint.h>
#include <stdlib.h>

#ifndef PK_NEWLIB_STDIO
#define PK_NEWLIB_STDIO 0
#endif

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];

extern int main(void);
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);

void Reset_Handler(void);
void pk_start_c(void);
void pk_default_handler(void);
void pk_fault_report(uint32_t ipsr, const uint32_t *frame);

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

/* 1. FPU on, then continue in C.  Uses only core registers. */
__attribute__((naked, noreturn)) void Reset_Handler(void)
{
    __asm volatile("ldr r0, =0xE000ED88      \n" /* CPACR */
                   "ldr r1, [r0]             \n"
                   "orr r1, r1, #(0xF << 20) \n" /* CP10, CP11: full access */
                   "str r1, [r0]             \n"
                   "dsb                      \n"
                   "isb                      \n"
                   "ldr r0, =__stack_top     \n" /* also correct when entered by a debugger, not reset */
                   "mov sp, r0               \n"
                   "b pk_start_c             \n"
                   ".ltorg                   \n");
}

/* -nostartfiles drops crti.o/crtn.o, which provide these for __libc_init_array/fini. */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

void pk_start_c(void)
{
    uint32_t *src = __data_load, *dst = __data_start;
    while (dst < __data_end) *dst++ = *src++;
    for (dst = __bss_start; dst < __bss_end; ++dst) *dst = 0u;
    /* paint the unused stack so the harness can report its high-water mark */
    {
        uint32_t *sp;
        __asm volatile("mov %0, sp" : "=r"(sp));
        for (dst = __stack_limit; dst < sp - 16; ++dst) *dst = 0xDEADBEEFu;
    }
#if PK_NEWLIB_STDIO
    initialise_monitor_handles();
#endif
    __libc_init_array();
    exit(main());
}

/* Semihosting SYS_WRITE0 and SYS_EXIT_EXTENDED, local so the fault path needs nothing else. */
static void sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

static void put_hex(char *p, uint32_t v)
{
    int i;
    for (i = 7; i >= 0; --i, v >>= 4) p[i] = "0123456789abcdef"[v & 0xFu];
}

void _exit(int status);
__attribute__((noreturn)) void _exit(int status)
{
    uint32_t ex[2];
    ex[0] = 0x20026u;               /* ADP_Stopped_ApplicationExit */
    ex[1] = (uint32_t)status;
    sh_call(0x20u, ex);             /* SYS_EXIT_EXTENDED: QEMU exits with `status` */
    for (;;) {}
}

void pk_fault_report(uint32_t ipsr, const uint32_t *frame)
{
    static char msg[] = "FAULT exc=xxxxxxxx pc=xxxxxxxx lr=xxxxxxxx\n";
    uint32_t ex[2];
    put_hex(msg + 10, ipsr & 0x1FFu);
    put_hex(msg + 22, frame[6]);
    put_hex(msg + 34, frame[5]);
    sh_call(0x04u, msg);
    ex[0] = 0x20026u;               /* ADP_Stopped_ApplicationExit */
    ex[1] = 128u + (ipsr & 0x1FFu);
    sh_call(0x20u, ex);             /* SYS_EXIT_EXTENDED */
    for (;;) {}
}

__attribute__((naked)) void pk_default_handler(void)
{
    __asm volatile("tst lr, #4      \n"
                   "ite eq          \n"
                   "mrseq r1, msp   \n"
                   "mrsne r1, psp   \n"
                   "mrs r0, ipsr    \n"
                   "b pk_fault_report \n");
}

typedef void (*pk_vector_t)(void);

/* Exceptions 0-15 plus 32 external interrupts (none used; all fault out). */
__attribute__((section(".isr_vector"), used)) const pk_vector_t pk_vectors[16 + 32] = {
    (pk_vector_t)(uintptr_t)__stack_top,
    Reset_Handler,
    pk_default_handler, /* NMI */
    pk_default_handler, /* HardFault */
    pk_default_handler, /* MemManage */
    pk_default_handler, /* BusFault */
    pk_default_handler, /* UsageFault */
    0,
    0,
    0,
    0,
    pk_default_handler, /* SVCall */
    pk_default_handler, /* DebugMon */
    0,
    pk_default_handler, /* PendSV */
    pk_default_handler, /* SysTick (polled, never enabled as an interrupt) */
    [16 ... 47] = pk_default_handler
};
