/* pk_detect.c - event detectors (thesis 3.2.1): touchdown, gated lift-off, apex.
 * Updated once per controller tick (1 ms) with the tick passed in; forces [N], vz [m/s].
 * Each update returns the latched `fired` flag (1 on the firing tick and after).
 * The debounce counts consecutive updates, so tick_fired = tick - (count - 1) assumes the
 * caller updates on every tick. */
#include "pronk/pk_detect.h"

static int count_above(const float f[PK_NUM_LEGS], float thr)
{
    int i, n = 0;
    for (i = 0; i < PK_NUM_LEGS; ++i) n += f[i] > thr;
    return n;
}

static int all_below(const float f[PK_NUM_LEGS], float thr)
{
    int i;
    for (i = 0; i < PK_NUM_LEGS; ++i)
        if (!(f[i] < thr)) return 0;
    return 1;
}

/* One debounced tick: count consecutive ticks with `cond`; latch after `debounce` of them,
 * dating the event to the first tick of the run.  Returns the latched flag. */
static int debounce_step(int *count, int debounce, int *fired, int64_t *tick_fired, int64_t tick, int cond)
{
    if (*fired) return 1;
    if (cond) {
        ++*count;
        if (*count >= debounce) {
            *fired = 1;
            *tick_fired = tick - (int64_t)(*count - 1);
        }
    } else {
        *count = 0;
    }
    return *fired;
}

void pk_touchdown_init(pk_touchdown_t *d, float threshold, int debounce)
{
    d->threshold = threshold;
    d->debounce = debounce > 0 ? debounce : 1;
    d->min_feet = PK_NUM_LEGS;
    d->count = 0;
    d->fired = 0;
    d->tick_fired = -1;
}

/* At least min_feet feet > threshold for `debounce` consecutive ticks; tick_fired = first
 * tick of that run (a shorter run, e.g. a bouncing foot, resets the count). */
int pk_touchdown_update(pk_touchdown_t *d, int64_t tick, const float foot_force[PK_NUM_LEGS])
{
    return debounce_step(&d->count, d->debounce, &d->fired, &d->tick_fired, tick,
                         !d->fired && count_above(foot_force, d->threshold) >= d->min_feet);
}

void pk_liftoff_init(pk_liftoff_t *d, float threshold, int debounce, int64_t tick_earliest)
{
    d->threshold = threshold;
    d->debounce = debounce > 0 ? debounce : 1;
    d->tick_earliest = tick_earliest;
    d->count = 0;
    d->fired = 0;
    d->tick_fired = -1;
}

/* All feet < threshold for `debounce` consecutive ticks, counted from tick_earliest on. */
int pk_liftoff_update(pk_liftoff_t *d, int64_t tick, const float foot_force[PK_NUM_LEGS])
{
    return debounce_step(&d->count, d->debounce, &d->fired, &d->tick_fired, tick,
                         !d->fired && tick >= d->tick_earliest && all_below(foot_force, d->threshold));
}

void pk_apex_init(pk_apex_t *d, int64_t tick_predicted, float vz_margin)
{
    d->tick_predicted = tick_predicted;
    d->vz_margin = vz_margin;
    d->fired = 0;
    d->tick_fired = -1;
}

/* Apex at the predicted tick or as soon as vz < -vz_margin, whichever comes first. */
int pk_apex_update(pk_apex_t *d, int64_t tick, float vz)
{
    if (d->fired) return 1;
    if (tick >= d->tick_predicted || vz < -d->vz_margin) {
        d->fired = 1;
        d->tick_fired = tick;
    }
    return d->fired;
}
