/* pronk_clock.c - pronk_now_s (msgs/pronk_clock.h). */
#define _POSIX_C_SOURCE 200809L
#include "pronk_clock.h"

#include <time.h>

double pronk_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
