/* pk_board.h - the two devices of the mps2 boards (QEMU mps2-an500 Cortex-M7, mps2-an386
 * Cortex-M4) the image uses: the SysTick counter (replay_main.c, pil_main.c) and UART0, a
 * CMSDK APB UART (pil_main.c).  Register-level, polled, no interrupts.
 *
 * SysTick runs on the processor clock (SYSCLK 25 MHz on mps2).  Under QEMU -icount shift=0 one
 * instruction takes 1 ns of virtual time, so one count = 40 instructions (DWT CYCCNT reads 0
 * in QEMU).  UART0 sits at 0x40004000 on both boards (QEMU hw/arm/mps2.c; the first -serial /
 * -chardev of the command line); the model holds one received byte at a time and does not
 * pace the baud rate. */
#ifndef PK_BOARD_H
#define PK_BOARD_H

#include <stdint.h>

#define PK_SYST_CSR           (*(volatile uint32_t *)0xE000E010u)
#define PK_SYST_RVR           (*(volatile uint32_t *)0xE000E014u)
#define PK_SYST_CVR           (*(volatile uint32_t *)0xE000E018u)
#define PK_SYST_MASK          0x00FFFFFFu   /* 24-bit down counter */
#define PK_SYST_ENABLE_CPUCLK 5u            /* CSR: ENABLE | CLKSOURCE (processor clock) */
#define PK_INSN_PER_COUNT     40u           /* instructions per count under -icount shift=0 */
#define PK_SYSCLK_HZ          25000000u     /* mps2 SYSCLK: counts per second of target time */

static inline void pk_systick_init(void)
{
    PK_SYST_RVR = PK_SYST_MASK;
    PK_SYST_CVR = 0u;
    PK_SYST_CSR = PK_SYST_ENABLE_CPUCLK;
}
static inline uint32_t pk_systick(void) { return PK_SYST_CVR; }
/* Counts from t0 to t1 (the counter counts down; one wrap at most). */
static inline uint32_t pk_systick_elapsed(uint32_t t0, uint32_t t1) { return (t0 - t1) & PK_SYST_MASK; }

/* CMSDK APB UART (Cortex-M System Design Kit, DDI0479): DATA, STATE, CTRL, INTSTATUS, BAUDDIV. */
#define PK_UART0_BASE        0x40004000u
#define PK_UART_DATA         (*(volatile uint32_t *)(PK_UART0_BASE + 0x00u))
#define PK_UART_STATE        (*(volatile uint32_t *)(PK_UART0_BASE + 0x04u))
#define PK_UART_CTRL         (*(volatile uint32_t *)(PK_UART0_BASE + 0x08u))
#define PK_UART_BAUDDIV      (*(volatile uint32_t *)(PK_UART0_BASE + 0x10u))
#define PK_UART_STATE_TXFULL 1u
#define PK_UART_STATE_RXFULL 2u
#define PK_UART_CTRL_TX_RX   3u             /* TX enable | RX enable */
#define PK_UART_BAUDDIV_MIN  16u            /* the smallest divider the UART accepts */

static inline void pk_uart_init(void)
{
    PK_UART_BAUDDIV = PK_UART_BAUDDIV_MIN;
    PK_UART_CTRL = PK_UART_CTRL_TX_RX;
}
/* The next received byte, or -1 when none is waiting. */
static inline int pk_uart_getc(void)
{
    return (PK_UART_STATE & PK_UART_STATE_RXFULL) ? (int)(PK_UART_DATA & 0xFFu) : -1;
}
static inline void pk_uart_write(const uint8_t *p, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        while (PK_UART_STATE & PK_UART_STATE_TXFULL) {}
        PK_UART_DATA = p[i];
    }
}

#endif
