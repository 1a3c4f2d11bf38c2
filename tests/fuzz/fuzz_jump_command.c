/* fuzz_jump_command.c - pk_jump_command with arbitrary commands on a standing Go1 (with the
 * shipped policy or none), then FOLLOW_TICKS of a simple world (standing readings, feet
 * unloaded for the planned flight): the first step of a taken command's check.  The check's
 * remaining ~37 ticks and the jump are pk_jump_tick's, fuzzed from a snapshot of every phase
 * by fuzz_jump_tick.  With PRONK_FUZZ_TO_END=1 in the environment (the smoke run in make
 * test) every taken command is followed up to MAX_TICKS, until its final result: ~2 000
 * ticks, ~30 ms per input under the sanitizers, too slow for the volume runs.
 * Input: [flags] then either raw command fields (NaN, inf, anything) or, flags & 2, every
 * value from one byte inside the robot's envelope (most of those plans are flown).  Commands
 * must be finite and, followed to the end, a taken command must end (tick_end) within
 * MAX_TICKS. */
#include "fuzz_util.h"

#include "go1/pk_policy_go1.h"

#define BOOT_TICKS 600    /* stand until the boot blend is done [ticks] */
#define MAX_TICKS  6000   /* ticks after the command at most (longest thrust + flight + landing is shorter) */
#define FOLLOW_TICKS 1    /* ticks after a taken command in the volume runs: the check starts */

static pk_jump_t boot[2]; /* 0 with the policy, 1 without (use_action only) */
static int64_t follow = FOLLOW_TICKS; /* ticks a taken command is followed */

static void build(void)
{
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    int64_t t;
    int k;
    for (k = 0; k < 2; ++k) {
        pk_jump_init(&boot[k], &pk_robot_go1, k == 0 ? &pk_policy_go1 : NULL);
        for (t = 0; t < BOOT_TICKS; ++t) {
            fz_stand_state(&pk_robot_go1, t, &st);
            pk_jump_tick(&boot[k], &st, &cmd);
        }
    }
}

static void read_cmd(fz_in_t *in, int in_envelope, pk_jump_cmd_t *c)
{
    const pk_robot_t *rb = &pk_robot_go1;
    float *tg = &c->target.dx;
    int i;
    memset(c, 0, sizeof *c);
    if (!in_envelope) {
        fz_bytes(in, &c->id, sizeof c->id);
        fz_bytes(in, tg, PK_TARGET_DIM * sizeof(float));
        c->use_action = fz_u8(in) & 1;
        fz_bytes(in, c->action, sizeof c->action);
        fz_bytes(in, &c->max_shorten, sizeof c->max_shorten);
        return;
    }
    c->id = fz_u8(in);
    for (i = 0; i < PK_TARGET_DIM; ++i) tg[i] = fz_range(in, rb->target_min[i], rb->target_max[i]);
    c->use_action = fz_u8(in) & 1;
    for (i = 0; i < PK_ACTION_DIM; ++i) c->action[i] = fz_range(in, rb->action_min[i], rb->action_max[i]);
    c->max_shorten = fz_range(in, 0.0f, PK_SHORTEN_MAX);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *e = getenv("PRONK_FUZZ_TO_END");
    (void)argc, (void)argv;
    if (e && !strcmp(e, "1")) follow = MAX_TICKS;
    build();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pk_jump_t j;
    fz_in_t in = { data, size };
    const uint8_t flags = fz_u8(&in);
    pk_jump_cmd_t c;
    pk_low_state_t st;
    pk_low_cmd_t cmd;
    int64_t t, t0;
    j = boot[flags & 1];
    read_cmd(&in, (flags & 2) != 0, &c);
    t0 = j.tick + 1;
    fz_stand_state(&pk_robot_go1, t0, &st);
    if (pk_jump_command(&j, &c, &st) == PK_RESULT_REJECTED) return 0;
    for (t = t0; t < t0 + follow && j.status.tick_end < 0; ++t) {
        fz_stand_state(&pk_robot_go1, t, &st);
        if (j.phase == PK_PHASE_FLIGHT_RETRACT || j.phase == PK_PHASE_FLIGHT_EXTEND) {
            memset(st.foot_force, 0, sizeof st.foot_force);
            memset(st.accel, 0, sizeof st.accel);
        }
        pk_jump_tick(&j, &st, &cmd);
        fz_check_cmd(&cmd);
    }
    if (follow == MAX_TICKS && j.status.tick_end < 0 && j.phase != PK_PHASE_STAND)
        abort();   /* a jump that never ends */
    return 0;
}
