/* The reading options every command that reads raw files shares. */
#include "cli.h"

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

static int push(const char ***arr, size_t *n, const char *s)
{
    const char **a = realloc(*arr, (*n + 1) * sizeof *a);
    if (!a)
        return -1;
    a[(*n)++] = s;
    *arr = a;
    return 0;
}

int cli_read_opt(struct cli_read *r, const char *cmd, int opt, const char *arg)
{
    switch (opt) {
    case 0x101:
        if (!mf_kind_known(arg))
            return cli_usage(cmd, "--kind '%s': expected tensile, dsc, tma, resistance, "
                             "uniaxial, joule or bending", arg);
        r->o.kind = arg;
        return 1;
    case 0x102:
    case 0x103:
        if (!strchr(arg, '=') || arg[0] == '=')
            return cli_usage(cmd, "--%s '%s': expected %s", opt == 0x102 ? "meta" : "map",
                             arg, opt == 0x102 ? "KEY=VALUE" : "NAME=HEADER");
        if (opt == 0x102 ? push(&r->meta, &r->o.nmeta, arg) : push(&r->map, &r->o.nmap, arg))
            return cli_usage(cmd, "out of memory");
        r->o.meta = r->meta;
        r->o.map = r->map;
        return 1;
    case 0x104:
        if (strcmp(arg, "tab") == 0 || strcmp(arg, "\\t") == 0)
            r->o.delimiter = '\t';
        else if (strcmp(arg, "space") == 0 || strcmp(arg, " ") == 0)
            r->o.delimiter = ' ';
        else if (strlen(arg) == 1 && strchr(",;\t|", arg[0]))
            r->o.delimiter = arg[0];
        else
            return cli_usage(cmd, "--delimiter '%s': expected , ; | tab or space", arg);
        return 1;
    case 0x105:
        if (strcmp(arg, ",") != 0 && strcmp(arg, ".") != 0)
            return cli_usage(cmd, "--decimal '%s': expected , or .", arg);
        r->o.decimal = arg[0];
        return 1;
    case 0x106:
        r->o.segment = arg;
        return 1;
    case 0x107:
        r->o.no_sidecar = 1;
        return 1;
    case 0x108: {
        char *end;
        errno = 0;
        unsigned long long v = strtoull(arg, &end, 10);
        if (errno || end == arg || *end || v == 0 || arg[0] == '-')
            return cli_usage(cmd, "--max-bytes '%s': expected a positive number of bytes", arg);
        r->o.max_bytes = (size_t)v;
        return 1;
    }
    default:
        return 0;
    }
}

int cli_read_add_meta(const char *cmd, const char *key, const char *value)
{
    struct cli_read *r = &cli_read_global;
    size_t l = strlen(key) + strlen(value) + 2;
    char *kv = malloc(l), **o = realloc(r->owned, (r->nowned + 1) * sizeof *o);
    if (o)
        r->owned = o;
    if (!kv || !o || push(&r->meta, &r->o.nmeta, kv)) {
        free(kv);
        return cli_usage(cmd, "out of memory");
    }
    snprintf(kv, l, "%s=%s", key, value);
    r->owned[r->nowned++] = kv;
    r->o.meta = r->meta;
    return CLI_OK;
}

void cli_read_free(struct cli_read *r)
{
    for (size_t i = 0; i < r->nowned; i++)
        free(r->owned[i]);
    free(r->owned);
    free(r->meta);
    free(r->map);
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
    static char mb[32];
    if (r->o.max_bytes) {
        snprintf(mb, sizeof mb, "%zu", r->o.max_bytes);
        ADD("--max-bytes", mb);
    }
#undef ADD
}
