/* pronk_clock.h - the monotonic wall clock of pronk's host programs (firmware/port,
 * sim_host/host, sim_host/bench, tests/sim_host).  For durations and pacing, never sim time.
 * C99, callable from C++; no LCM dependency (build/lib/libpronk_msgs.a, object of its own). */
#ifndef PRONK_CLOCK_H
#define PRONK_CLOCK_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds of CLOCK_MONOTONIC. */
double pronk_now_s(void);

#ifdef __cplusplus
}
#endif

#endif
