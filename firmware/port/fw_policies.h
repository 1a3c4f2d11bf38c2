/* fw_policies.h - registry of the networks compiled into this firmware build.
 * The table is generated at build time (firmware/port/port.mk) from policy/<name>/pk_policy_<name>.c. */
#ifndef FW_POLICIES_H
#define FW_POLICIES_H
#include "pronk/pk_policy.h"

const pk_mlp_t *fw_policy_find(const char *name);   /* NULL if not compiled in */
const pk_mlp_t *fw_policy_default(void);            /* go1 when shipped, else testnet */
const char *fw_policy_names(void);                  /* comma-separated list */
#endif
