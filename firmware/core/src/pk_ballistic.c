/* pk_ballistic.c - CoM projectile motion after lift-off (thesis eq. 2.21):
 *   c(t) = c_lo + v_lo t - (0, 0, g t^2 / 2),  apex at t = vz / g,
 *   landing at the descending root of z(t) = z_land.  [m, m/s, s] */
#include <math.h>
#include "pronk/pk_ballistic.h"

void pk_ballistic_predict(const float c_lo[3], const float v_lo[3], float z_land, pk_ballistic_t *out)
{
    const float vz = v_lo[2];
    const float h = c_lo[2] - z_land;            /* height above the landing level */
    const float disc = vz * vz + 2.0f * PK_G * h; /* discriminant of g/2 t^2 - vz t - h = 0 */
    float t;
    int i;

    if (vz > 0.0f) {
        out->t_apex = vz / PK_G;
        out->apex_z = c_lo[2] + 0.5f * vz * vz / PK_G;
    } else {
        out->t_apex = 0.0f;
        out->apex_z = c_lo[2];
    }

    out->lands = 0;
    out->t_flight = 0.0f;
    for (i = 0; i < 3; ++i) out->landing[i] = c_lo[i];
    if (!(disc >= 0.0f)) return;                 /* apex below z_land (or non-finite) */
    {
        const float sq = sqrtf(disc);
        /* larger root (vz + sq) / g, written without cancellation for vz < 0 */
        if (vz >= 0.0f) t = (vz + sq) / PK_G;
        else if (sq - vz > 0.0f) t = 2.0f * h / (sq - vz);
        else t = 0.0f;
    }
    if (!(t >= 0.0f)) return;                   /* both crossings before lift-off */
    out->lands = 1;
    out->t_flight = t;
    out->landing[0] = c_lo[0] + v_lo[0] * t;
    out->landing[1] = c_lo[1] + v_lo[1] * t;
    out->landing[2] = z_land;
}
