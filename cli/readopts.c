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

void cli_read_argv(const struct cli_read *r, char **argv, int *argc, int max)
{
    static char delim[2], dec[2];
#define ADD(a, b)                                                              \
    do {                                                                       \
        if (*argc + 2 <= max) {                                                \
            argv[(*argc)++] = (char *)(a);                                     \
            argv[(*argc)++] = (char *)(b);                                     \
        }                                                                      \
    } while (0)
    if (!r)
        return;
    if (r->o.kind)
        ADD("--kind", r->o.kind);
    for (size_t i = 0; i < r->o.nmeta; i++)
        ADD("--meta", r->o.meta[i]);
    for (size_t i = 0; i < r->o.nmap; i++)
        ADD("--map", r->o.map[i]);
    if (r->o.delimiter) {
        delim[0] = r->o.delimiter;
        ADD("--delimiter", r->o.delimiter == '\t' ? "tab" : r->o.delimiter == ' ' ? "space" : delim);
    }
    if (r->o.decimal) {
        dec[0] = r->o.decimal;
        ADD("--decimal", dec);
    }
    if (r->o.segment)
        ADD("--segment", r->o.segment);
    if (r->o.no_sidecar && *argc < max)
        argv[(*argc)++] = "--no-sidecar";
    if (r->o.skip_bad_rows && *argc < max)
        argv[(*argc)++] = "--skip-bad-rows";
    static char mb[32];
    if (r->o.max_bytes) {
        snprintf(mb, sizeof mb, "%zu", r->o.max_bytes);
        ADD("--max-bytes", mb);
    }
#undef ADD
}
