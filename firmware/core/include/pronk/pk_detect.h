/* pk_detect.h - lift-off, apex and touchdown detectors.  Each is a small state struct
 * updated once per tick with the tick passed in (no clock of their own). */
#ifndef PK_DETECT_H
#define PK_DETECT_H

#include "pk_types.h"

/* Touchdown: at least `min_feet` feet (init: all four) above `threshold` [N] for `debounce`
 * consecutive ticks. */
typedef struct {
    float threshold;
    int debounce;
    int min_feet;
    int count;
    int fired;
    int64_t tick_fired;   /* first tick of the debounced run, -1 until fired */
} pk_touchdown_t;
void pk_touchdown_init(pk_touchdown_t *d, float threshold, int debounce);
int pk_touchdown_update(pk_touchdown_t *d, int64_t tick, const float foot_force[PK_NUM_LEGS]);

/* Lift-off: all feet below `threshold` for `debounce` ticks, counted only once
 * tick >= tick_earliest (gate by the planned thrust time: a fast squat unloads feet early). */
typedef struct {
    float threshold;
    int debounce;
    int64_t tick_earliest;
    int count;
    int fired;
    int64_t tick_fired;
} pk_liftoff_t;
void pk_liftoff_init(pk_liftoff_t *d, float threshold, int debounce, int64_t tick_earliest);
int pk_liftoff_update(pk_liftoff_t *d, int64_t tick, const float foot_force[PK_NUM_LEGS]);

/* Apex: predicted apex tick (from the lift-off velocity) reached, or the vertical velocity
 * estimate vz [m/s] (integrated IMU) below -vz_margin, whichever comes first. */
typedef struct {
    int64_t tick_predicted;
    float vz_margin;
    int fired;
    int64_t tick_fired;
} pk_apex_t;
void pk_apex_init(pk_apex_t *d, int64_t tick_predicted, float vz_margin);
int pk_apex_update(pk_apex_t *d, int64_t tick, float vz);

#endif
