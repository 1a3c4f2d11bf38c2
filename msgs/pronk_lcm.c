/* pronk_lcm.c - lcm_create retries and socket wait (msgs/pronk_lcm.h). */
#define _POSIX_C_SOURCE 200809L
#include "pronk_lcm.h"

#include <sys/select.h>
#include <time.h>

lcm_t *pronk_lcm_create(const char *url)
{
    lcm_t *lcm = NULL;
    int i;
    for (i = 0; i < PRONK_LCM_CREATE_TRIES && !lcm; ++i) {
        lcm = lcm_create(url);
        if (!lcm) {
            struct timespec pause = { 0, PRONK_LCM_CREATE_PAUSE_NS };
            nanosleep(&pause, NULL);
        }
    }
    return lcm;
}

int pronk_lcm_wait(lcm_t *lcm, double timeout_s)
{
    int fd = lcm_get_fileno(lcm);
    fd_set rd;
    struct timeval tv;
    FD_ZERO(&rd);
    FD_SET(fd, &rd);
    if (timeout_s < 0) timeout_s = 0;
    tv.tv_sec = (long)timeout_s;
    tv.tv_usec = (long)((timeout_s - (double)tv.tv_sec) * 1e6);
    return select(fd + 1, &rd, NULL, NULL, &tv) > 0;
}
