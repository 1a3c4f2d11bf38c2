/* pk_codes.c - name strings of the enumerations, generated from the lists in pk_codes.h. */
#include "pronk/pk_codes.h"

#define PK_CODES_NAME_(suffix, name) #name,

static const char *const phase_names[] = { PK_PHASE_LIST(PK_CODES_NAME_) };
static const char *const result_names[] = { PK_RESULT_LIST(PK_CODES_NAME_) };
static const char *const reason_names[] = { PK_REASON_LIST(PK_CODES_NAME_) };

static const char *name_of(const char *const *names, int count, int i)
{
    return i >= 0 && i < count ? names[i] : "unknown";
}

const char *pk_phase_str(pk_phase_t p) { return name_of(phase_names, PK_PHASE_COUNT, (int)p); }
const char *pk_result_str(pk_result_t r) { return name_of(result_names, PK_RESULT_COUNT, (int)r); }
const char *pk_reason_str(pk_reason_t r) { return name_of(reason_names, PK_REASON_COUNT, (int)r); }
