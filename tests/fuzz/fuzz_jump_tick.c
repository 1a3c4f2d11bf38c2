/* fuzz_jump_tick.c - pk_jump_tick with arbitrary low_state sequences, from a standing robot,
 * a pending check or a running thrust.  Input: [start] then records [kind][...]: kind 0 a raw
 * reading (all 50 floats from the input: NaN, inf, anything), 1 a standing reading perturbed in
 * up to 8 floats, 2 the flight world (feet unloaded, free fall) perturbed, 3 the previous
 * reading again, 4 a standing reading with one float set to +-10^k (k < 39: finite, but maybe
 * far outside what a sensor reads).  The tick advances by 1 + (kind >> 4) % 3 (gaps the port
 * accepts).  Every
 * command must be finite and the phase valid. */
#include "fuzz_util.h"

#include "go1/pk_policy_go1.h"

#define BOOT_TICKS 600       /* stand until the boot blend is done [ticks] */
#define THRUST_IN  60        /* ticks after the command: the check passed, thrust runs [ticks] */
#define MAX_STEPS  4000      /* ticks per input at most */

static pk_jump_t boot[3];    /* 0 standing, 1 checking, 2 in thrust (built once) */

static void build(void)
{
    static const float tg[6] = { 0.3f, 0, 0, 0, 0, 0 };
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    pk_jump_cmd_t c;
    int64_t t;
    pk_jump_init(&boot[0], &pk_robot_go1, &pk_policy_go1);
    for (t = 0; t < BOOT_TICKS; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        pk_jump_tick(&boot[0], &st, &cmd);
    }
    boot[1] = boot[0];
    memset(&c, 0, sizeof c);
    c.id = 1;
    memcpy(&c.target, tg, sizeof tg);
    fz_stand_state(&pk_robot_go1, t, &st);
    (void)pk_jump_command(&boot[1], &c, &st);
    boot[2] = boot[1];
    for (; t < BOOT_TICKS + THRUST_IN; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        pk_jump_tick(&boot[2], &st, &cmd);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pk_jump_t j;
    static int built = 0;
    fz_in_t in = { data, size };
    pk_low_state_t st, prev;
    pk_low_cmd_t cmd;
    int steps;
    if (!built) build(), built = 1;
    j = boot[fz_u8(&in) % 3];
    fz_stand_state(&pk_robot_go1, j.tick, &prev);
    for (steps = 0; in.n && steps < MAX_STEPS; ++steps) {
        const uint8_t kind = fz_u8(&in);
        const int64_t tick = prev.tick + 1 + (kind >> 4) % 3;
        switch (kind % 5) {
        case 0: fz_bytes(&in, st.q, sizeof st - sizeof st.tick); break;
        case 1:
            fz_stand_state(&pk_robot_go1, tick, &st);
            fz_perturb(&in, &st, fz_u8(&in) % 8, 0.05f);
            break;
        case 2:
            fz_stand_state(&pk_robot_go1, tick, &st);
            memset(st.foot_force, 0, sizeof st.foot_force);
            memset(st.accel, 0, sizeof st.accel);
            fz_perturb(&in, &st, fz_u8(&in) % 8, 0.5f);
            break;
        case 3: st = prev; break;
        default: {
            const uint8_t at = fz_u8(&in), e = fz_u8(&in);
            fz_stand_state(&pk_robot_go1, tick, &st);
            *fz_field(&st, at) = (e & 128 ? -1.0f : 1.0f) * powf(10.0f, (float)(e % 39));
            break;
        }
        }
        st.tick = tick;
        pk_jump_tick(&j, &st, &cmd);
        fz_check_cmd(&cmd);
        if (cmd.tick != tick || (int)j.phase < 0 || j.phase >= PK_PHASE_COUNT) abort();
        prev = st;
    }
    return 0;
}
