/* pronk_lcm.h - what every LCM program of pronk needs the same way (firmware/port,
 * sim_host/host, sim_host/bench, tests/sim_host): a robust lcm_create and a bounded wait for
 * the LCM socket, plus the monotonic clock (pronk_clock.h).  C99, callable from C++. */
#ifndef PRONK_LCM_H
#define PRONK_LCM_H

#include <lcm/lcm.h>

#include "pronk_clock.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PRONK_LCM_CREATE_TRIES    5           /* lcm_create attempts */
#define PRONK_LCM_CREATE_PAUSE_NS 200000000L  /* pause between attempts [ns] */

/* lcm_create(url) (NULL: the default provider), retried: udpm's lcm_create runs a multicast
 * self-test that can time out on a loaded machine.  NULL when every attempt failed. */
lcm_t *pronk_lcm_create(const char *url);

/* 1 when the LCM socket is readable within timeout_s (< 0: 0), else 0 (also on EINTR:
 * the caller re-checks its stop flag). */
int pronk_lcm_wait(lcm_t *lcm, double timeout_s);

#ifdef __cplusplus
}
#endif

#endif
