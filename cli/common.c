/* Shared front-end helpers: output files, messages, common options. */
#include "cli_read.h"

#include <errno.h>

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>


/* s to fp with its control characters escaped (a newline in a file's
 * name printed raw would forge a line of the diagnostics). */
static void put_escaped(FILE *fp, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\n')
            fputs("\\n", fp);
        else if (c == '\r')
            fputs("\\r", fp);
        else if (c < 0x20 && c != '\t')
            fprintf(fp, "\\x%02x", c);
        else
            fputc(c, fp);
    }
}

void cli_msg(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char buf[4096];
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    cli_progress_clear(); /* a note never runs into a bar */
    fputs("matfit: ", stderr);
    put_escaped(stderr, buf);
    fputc('\n', stderr);
}

int cli_usage(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "matfit %s: ", cmd ? cmd : "");
    vfprintf(stderr, fmt, ap);
    /* help's own mistakes point at the list of commands */
    if (cmd && strcmp(cmd, "help") == 0)
        fprintf(stderr, "\nTry 'matfit --help' for the commands.\n");
    else
        fprintf(stderr, "\nTry 'matfit help %s'.\n", cmd ? cmd : "");
    va_end(ap);
    return CLI_USAGE;
}

int cli_fail(const mf_error *err)
{
    cli_msg("%s", err->msg[0] ? err->msg : mf_strstatus(err->code));
    return CLI_INPUT;
}

int cli_out_open(struct cli_out *o, const char *path)
{
    memset(o, 0, sizeof *o);
    if (!path || strcmp(path, "-") == 0) {
        o->fp = stdout;
        return CLI_OK;
    }
    mf_error err = {0};
    if (mf_atomic_open(&o->a, path, &err) != MF_OK)
        return cli_fail(&err);
    o->fp = o->a.fp;
    o->to_file = 1;
    return CLI_OK;
}

int cli_out_close(struct cli_out *o, int ok)
{
    if (!o->to_file) {
        fflush(stdout);
        return ok ? CLI_OK : CLI_INPUT;
    }
    if (!ok) {
        mf_atomic_abort(&o->a);
        return CLI_INPUT;
    }
    mf_error err = {0};
    if (mf_atomic_commit(&o->a, &err) != MF_OK)
        return cli_fail(&err);
    return CLI_OK;
}

void cli_help(const char *cmd, FILE *fp)
{
    const struct cli_command *c = cli_find(cmd);
    if (c)
        fputs(c->usage, fp);
}

int cli_common_opt(struct cli_common *c, int opt, const char *arg)
{
    switch (opt) {
    case 'o': c->output = arg; return 1;
    case 'J': c->json = 1; return 1;
    case 'q': cli_quiet = 1; return 1;
    case 'h': return -1;
    default: return 0;
    }
}

int cli_number(const char *cmd, const char *opt, const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !isfinite(v))
        return cli_usage(cmd, "option %s takes a number, not '%s'", opt, s);
    *out = v;
    return CLI_OK;
}

int cli_json(FILE *fp, json_t *doc)
{
    if (!doc) {
        cli_msg("internal error: the JSON document could not be built");
        return CLI_INPUT;
    }
    errno = 0;
    int rc = json_dumpf(doc, fp, MF_JSON_FLAGS);
    fputc('\n', fp);
    json_decref(doc);
    if (rc != 0 || ferror(fp)) {
        /* a full disk, a closed pipe: said, never a silent exit 1 */
        cli_msg("%s: cannot write: %s", fp == stdout ? "standard output" : "the JSON output",
                strerror(errno ? errno : EIO));
        return CLI_INPUT;
    }
    return CLI_OK;
}

int cli_json_file(const char *path, json_t *doc)
{
    mf_error err = {0};
    mf_atomic a;
    if (mf_atomic_open(&a, path, &err) != MF_OK) {
        json_decref(doc);
        return cli_fail(&err);
    }
    if (cli_json(a.fp, doc) != CLI_OK) {
        mf_atomic_abort(&a);
        return CLI_INPUT;
    }
    if (mf_atomic_commit(&a, &err) != MF_OK)
        return cli_fail(&err);
    return CLI_OK;
}

struct option *cli_options_join(const struct option *a, size_t na,
                                const struct option *b)
{
    size_t nb = 0;
    while (b && b[nb].name)
        nb++;
    struct option *all = calloc(na + nb + 1, sizeof *all);
    if (!all)
        return NULL;
    memcpy(all, a, na * sizeof *all);
    if (nb)
        memcpy(all + na, b, nb * sizeof *all);
    return all;
}

int cli_parse(const char *cmd, int argc, char **argv,
              const struct option *extra, struct cli_common *c, cli_optfn fn,
              void *ctx, int *first)
{
    static const struct option common[] = {CLI_COMMON_LONGOPTS};
    size_t ne = 0;
    while (extra && extra[ne].name)
        ne++;
    struct option *opts =
        cli_options_join(common, sizeof common / sizeof common[0], extra);
    if (!opts) {
        cli_msg("%s: out of memory", cmd);
        return CLI_INPUT;
    }
    /* Short options: -o FILE, -h, plus any single-letter extras. */
    char shortopts[64] = ":o:hq";
    size_t sl = strlen(shortopts);
    for (size_t i = 0; i < ne && sl + 3 < sizeof shortopts; i++)
        if (extra[i].val > 0 && extra[i].val < 128 &&
            ((extra[i].val >= 'a' && extra[i].val <= 'z') ||
             (extra[i].val >= 'A' && extra[i].val <= 'Z')) &&
            extra[i].val != 'J') {
            shortopts[sl++] = (char)extra[i].val;
            if (extra[i].has_arg == required_argument)
                shortopts[sl++] = ':';
            shortopts[sl] = '\0';
        }
    memset(c, 0, sizeof *c);
    cli_read_free(&cli_read_global);
    optind = 0;
    opterr = 0;
    int opt, rc = CLI_OK;
    while ((opt = getopt_long(argc, argv, shortopts, opts, NULL)) != -1) {
        if (opt == '?') {
            if (optopt)
                rc = cli_usage(cmd, "unknown option '-%c'", optopt);
            else
                rc = cli_usage(cmd, "unknown option '%s'", argv[optind - 1]);
            break;
        }
        if (opt == ':') {
            rc = cli_usage(cmd, "option '%s' needs a value", argv[optind - 1]);
            break;
        }
        int h = cli_common_opt(c, opt, optarg);
        if (h < 0) {
            cli_help(cmd, stdout);
            rc = -1;
            break;
        }
        if (h)
            continue;
        if (!fn || (rc = fn(opt, optarg, ctx)) != CLI_OK)
            break;
    }
    free(opts);
    *first = optind;
    return rc;
}
