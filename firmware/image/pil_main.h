/* pil_main.h - the processor-in-the-loop port of the image (pil_main.c), entered from the
 * image's main (replay_main.c) when the semihosting command line is `pil`. */
#ifndef PIL_MAIN_H
#define PIL_MAIN_H

#include "pronk/pk_policy.h"

/* Serve the UART link with the Go1 controller flying `net` until the host sends STOP;
 * returns the exit status (0). */
int pk_pil_main(const pk_mlp_t *net);

#endif
