/* pk_ballistic.h - projectile motion of the CoM from a lift-off state (thesis eq. 2.21),
 * apex and landing prediction, and the feasibility verdict. */
#ifndef PK_BALLISTIC_H
#define PK_BALLISTIC_H

#include "pk_types.h"

typedef struct {
    int lands;          /* 1 if the CoM comes down to z_land after lift-off */
    float t_apex;         /* time from lift-off to apex [s] (0 if vz <= 0) */
    float apex_z;         /* apex CoM height [m] */
    float t_flight;       /* time from lift-off to z = z_land on the way down [s] */
    float landing[3];     /* CoM position at z = z_land [m] */
} pk_ballistic_t;

/* c_lo, v_lo: CoM lift-off position/velocity; z_land: CoM height at touchdown. */
void pk_ballistic_predict(const float c_lo[3], const float v_lo[3], float z_land, pk_ballistic_t *out);

#endif
