/* fuzz_jump_tick.c - pk_jump_tick with arbitrary low_state sequences, from a snapshot of every
 * phase of a jump: standing, a pending check, thrust, the two flight phases and landing (the
 * snapshots are built once in a simple world: standing readings on the ground, feet unloaded
 * and free fall in the air).  Input: [start] then records [kind][...]: kind 0 a raw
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

enum { SNAP_STAND, SNAP_CHECK, SNAP_THRUST, SNAP_RETRACT, SNAP_EXTEND, SNAP_LANDING, SNAP_N };
static pk_jump_t boot[SNAP_N];   /* one per phase (built once) */

/* The simple world's reading for j's phase: standing, or (in the air) unloaded, free fall. */
static void world_state(const pk_jump_t *j, int64_t t, pk_low_state_t *st)
{
    fz_stand_state(&pk_robot_go1, t, st);
    if (j->phase == PK_PHASE_FLIGHT_RETRACT) {
        memset(st->foot_force, 0, sizeof st->foot_force);
        memset(st->accel, 0, sizeof st->accel);
    }
}

/* Tick j in the simple world until its phase is ph (at most MAX_STEPS ticks). */
static void advance_to(pk_jump_t *j, int64_t *t, pk_phase_t ph)
{
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    int k;
    for (k = 0; k < MAX_STEPS && j->phase != ph; ++k, ++*t) {
        world_state(j, *t, &st);
        pk_jump_tick(j, &st, &cmd);
    }
}

static const pk_phase_t snap_phase[SNAP_N] = { PK_PHASE_STAND, PK_PHASE_CHECK, PK_PHASE_THRUST,
                                               PK_PHASE_FLIGHT_RETRACT, PK_PHASE_FLIGHT_EXTEND,
                                               PK_PHASE_LANDING };

static void build(void)
{
    static const float tg[6] = { 0.3f, 0, 0, 0, 0, 0 };
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    pk_jump_cmd_t c;
    int64_t t;
    int k;
    pk_jump_init(&boot[SNAP_STAND], &pk_robot_go1, &pk_policy_go1);
    for (t = 0; t < BOOT_TICKS; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        pk_jump_tick(&boot[SNAP_STAND], &st, &cmd);
    }
    boot[SNAP_CHECK] = boot[SNAP_STAND];
    memset(&c, 0, sizeof c);
    c.id = 1;
    memcpy(&c.target, tg, sizeof tg);
    fz_stand_state(&pk_robot_go1, t, &st);
    (void)pk_jump_command(&boot[SNAP_CHECK], &c, &st);
    boot[SNAP_THRUST] = boot[SNAP_CHECK];
    for (; t < BOOT_TICKS + THRUST_IN; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        pk_jump_tick(&boot[SNAP_THRUST], &st, &cmd);
    }
    boot[SNAP_RETRACT] = boot[SNAP_THRUST];
    advance_to(&boot[SNAP_RETRACT], &t, PK_PHASE_FLIGHT_RETRACT);
    boot[SNAP_EXTEND] = boot[SNAP_RETRACT];
    advance_to(&boot[SNAP_EXTEND], &t, PK_PHASE_FLIGHT_EXTEND);
    boot[SNAP_LANDING] = boot[SNAP_EXTEND];
    advance_to(&boot[SNAP_LANDING], &t, PK_PHASE_LANDING);
    for (k = 0; k < SNAP_N; ++k)
        if (boot[k].phase != snap_phase[k]) abort();   /* the world no longer reaches a phase */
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
    j = boot[fz_u8(&in) % SNAP_N];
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
