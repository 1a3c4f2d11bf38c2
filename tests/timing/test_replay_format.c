/* test_replay_format.c - the replay formats against their one definition, the field tables of
 * tests/timing/pk_replay.h (and msgs/pronk_fields.h):
 *   1. every table row of replay_format.md, in order, is "| offset | type | name..." of the
 *      table entry at that place (offsets summed from the entries' sizes);
 *   2. a header and a state record survive pkr_put_* -> pkr_get_* field for field, and a wrong
 *      magic or version is refused.
 * usage: test_replay_format tests/timing/replay_format.md */
#include <stdio.h>
#include <string.h>

#include "pk_replay.h"

#define PKR_TYPE_MAGIC  "char[]"
#define PKR_TYPE_CONST  "uint32"
#define PKR_TYPE_U32    "uint32"
#define PKR_TYPE_I32    "int32"
#define PKR_TYPE_I64    "int64"
#define PKR_TYPE_F32    "float"
#define PKR_TYPE_F32V   "float[]"
#define PKR_TYPE_CHARS  "char[]"
#define PKR_TYPE_TARGET "float[]"

#define MAX_ROWS 96
typedef struct { char row[MAX_ROWS][96]; int n; uint32_t off; } layout_t;

static void add_row(layout_t *l, const char *type, int n, uint32_t bytes, const char *name)
{
    const char *br = strstr(type, "[]");
    if (l->n >= MAX_ROWS) return;
    if (br) snprintf(l->row[l->n], sizeof l->row[0], "| %u | %.*s[%d] | %s", (unsigned)l->off,
                     (int)(br - type), type, n, name);
    else snprintf(l->row[l->n], sizeof l->row[0], "| %u | %s | %s", (unsigned)l->off, type, name);
    l->n++;
    l->off += bytes;
}
/* A new record: offsets restart at 0. */
#define ROW_(kind, n, f, name) add_row(&l, PKR_TYPE_##kind, n, PKR_BYTES_##kind(n), name);
#define RECORD_(table) l.off = 0; table(ROW_)

static int check_doc(const char *path)
{
    static layout_t l;
    char line[512];
    int i = 0, bad = 0;
    FILE *f = fopen(path, "r");
    if (!f) { perror(path); return 1; }
    RECORD_(PKR_HEADER_FIELDS)
    RECORD_(PKR_STATE_FIELDS)
    RECORD_(PKR_OUT_HEADER_FIELDS)
    RECORD_(PKR_OUT_FIELDS)
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "| ", 2) != 0 || line[2] < '0' || line[2] > '9') continue;  /* offset rows */
        if (i >= l.n) { printf("replay_format.md: extra row: %s", line); bad = 1; continue; }
        if (strncmp(line, l.row[i], strlen(l.row[i])) != 0) {
            printf("replay_format.md: row %d is\n  %s  the tables say\n  %s ...\n", i + 1, line, l.row[i]);
            bad = 1;
        }
        ++i;
    }
    fclose(f);
    if (i < l.n) { printf("replay_format.md: %d rows, the tables have %d (next: %s)\n", i, l.n, l.row[i]); bad = 1; }
    printf("replay_format.md: %d layout rows checked against the field tables: %s\n", l.n, bad ? "FAIL" : "ok");
    return bad;
}

static void fill(void *p, size_t n, unsigned seed)
{
    unsigned char *b = (unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) b[i] = (unsigned char)(seed + 37u * (unsigned)i);
}

static int check_roundtrip(void)
{
    static uint8_t hb[PKR_HEADER_SIZE], sb[PKR_STATE_SIZE];
    pkr_header_t h, g;
    pk_low_state_t s, t;
    int i, bad = 0;
    memset(&h, 0, sizeof h);
    h.version = PKR_VERSION; h.n_ticks = 1234u; h.flags = PKR_FLAG_HIL; h.cmd_tick = -5;
    h.cmd.id = 0x0102030405060708LL; h.cmd.use_action = 1; h.cmd.max_shorten = 0.25f;
    h.cmd.target.dx = 0.5f; h.cmd.target.dy = -0.1f; h.cmd.target.dz = 0.05f;
    h.cmd.target.droll = 0.01f; h.cmd.target.dpitch = -0.02f; h.cmd.target.dyaw = 0.3f;
    for (i = 0; i < PK_ACTION_DIM; ++i) h.cmd.action[i] = 0.1f * (float)i - 0.3f;
    strcpy(h.robot, "go1");
    strcpy(h.source, "0123456789abcdef");         /* all 16 stored characters */
    pkr_put_header(hb, &h);
    if (pkr_get_header(hb, &g) != 0 || memcmp(&g, &h, sizeof h) != 0) { printf("header round trip differs\n"); bad = 1; }
    hb[0] ^= 1u;
    if (pkr_get_header(hb, &g) != 1) { printf("a wrong magic is not refused\n"); bad = 1; }
    hb[0] ^= 1u; hb[8] ^= 1u;
    if (pkr_get_header(hb, &g) != 2) { printf("a wrong version is not refused\n"); bad = 1; }
    fill(&s, sizeof s, 11u);
    pkr_put_state(sb, &s);
    fill(&t, sizeof t, 99u);
    pkr_get_state(sb, &t);
    if (memcmp(&s, &t, sizeof s) != 0) { printf("state round trip differs\n"); bad = 1; }
    printf("header / state round trip: %s\n", bad ? "FAIL" : "ok");
    return bad;
}

int main(int argc, char **argv)
{
    int failed;
    if (argc != 2) { fprintf(stderr, "usage: %s replay_format.md\n", argv[0]); return 2; }
    failed = check_doc(argv[1]) + check_roundtrip();
    printf("%d passed, %d failed\n", 2 - failed, failed);
    return failed != 0;
}
