/* The reading options every command that reads raw files shares. */
#include "cli_read.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct cli_read cli_read_global;

int cli_open(const char *path, unsigned flags, mf_dataset **ds, mf_error *err)
{
    return mf_dataset_open(path, &cli_read_global.o, flags, ds, err);
}

int cli_read_handle(const char *cmd, int opt, const char *arg)
{
    int h = cli_read_opt(&cli_read_global, cmd, opt, arg);
    return h == 1 ? CLI_OK : h == 0 ? -1 : h;
}

/* The option's name from its getopt code (CLI_READ_LONGOPTS). */
static const char *read_opt_name(int opt)
{
    static const struct option o[] = {CLI_READ_LONGOPTS, {0, 0, 0, 0}};
    for (const struct option *p = o; p->name; p++)
        if (p->val == opt)
            return p->name;
    return NULL;
}

static int set(struct cli_read *r, const char *cmd, const char *name, const char *arg)
{
    mf_error err = {0};
    if (!r->cfg && !(r->cfg = mf_read_config_alloc()))
        return cli_usage(cmd, "out of memory");
    if (mf_read_config_set(r->cfg, name, arg, &err) != MF_OK)
        return cli_usage(cmd, "%s", err.msg);
    r->o = *mf_read_config_opts(r->cfg);
    return 1;
}

int cli_read_opt(struct cli_read *r, const char *cmd, int opt, const char *arg)
{
    const char *name = read_opt_name(opt);
    return name ? set(r, cmd, name, arg) : 0;
}

int cli_read_add_meta(const char *cmd, const char *key, const char *value)
{
    size_t l = strlen(key) + strlen(value) + 2;
    char *kv = malloc(l);
    if (!kv)
        return cli_usage(cmd, "out of memory");
    snprintf(kv, l, "%s=%s", key, value);
    int rc = set(&cli_read_global, cmd, "meta", kv);
    free(kv);
    return rc == 1 ? CLI_OK : rc;
}

void cli_read_free(struct cli_read *r)
{
    mf_read_config_free(r->cfg);
    memset(r, 0, sizeof *r);
}
