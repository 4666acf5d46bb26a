/* matfit front end: the only code that prints, reads options or exits.
 * Exit codes: 0 success, 1 bad input or a failed fit, 2 bad usage. */
#ifndef MATFIT_CLI_H
#define MATFIT_CLI_H

#include <getopt.h>
#include <jansson.h>
#include <stdio.h>

#include "matfit/atomic.h"
#include "matfit/error.h"
#include "matfit/json.h"

enum { CLI_OK = 0, CLI_INPUT = 1, CLI_USAGE = 2 };

struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    const char *usage; /* full help text */
};

const struct cli_command *cli_find(const char *name);

/* Where results go: stdout, or -o FILE written atomically. */
struct cli_out {
    FILE *fp;
    mf_atomic a;
    int to_file;
};
int cli_out_open(struct cli_out *o, const char *path);
/* Commits when ok (returns CLI_OK or CLI_INPUT), discards otherwise. */
int cli_out_close(struct cli_out *o, int ok);

void cli_msg(const char *fmt, ...) __attribute__((format(__printf__, 1, 2)));
int cli_usage(const char *cmd, const char *fmt, ...)
    __attribute__((format(__printf__, 2, 3)));
int cli_fail(const mf_error *err);
void cli_help(const char *cmd, FILE *fp);

/* Options every command takes: -o FILE, --json, -h/--help. */
struct cli_common {
    const char *output;
    int json;
};
#define CLI_COMMON_LONGOPTS                                                    \
    {"output", required_argument, NULL, 'o'},                                  \
        {"json", no_argument, NULL, 'J'}, {"help", no_argument, NULL, 'h'},    \
        {"quiet", no_argument, NULL, 'q'}

/* ---- progress (cli/progress.c) --------------------------------------- */

/* -q, --quiet: no progress bar (one is drawn only on a terminal anyway). */
extern int cli_quiet;
/* An mf_progress_fn: a bar on standard error when it is a terminal. */
void cli_progress(void *ctx, size_t done, size_t total, const char *what);
/* Clears a bar from the line (cli_msg does before it writes). */
void cli_progress_clear(void);
/* Handles a common option; returns 1 if handled, -1 for --help (exit 0). */
int cli_common_opt(struct cli_common *c, int opt, const char *arg);

/* Parses a number option; returns 0 or prints a usage error. */
int cli_number(const char *cmd, const char *opt, const char *s, double *out);

/* Prints a JSON document followed by a newline. */
int cli_json(FILE *fp, json_t *doc);
/* The same into the file at path, atomically (the document is taken). */
int cli_json_file(const char *path, json_t *doc);

/* The option loop every command shares.  `extra` lists the command's own
 * long options (terminated by a zero entry), handled by fn.  Returns
 * CLI_OK with *first set to the first operand, CLI_USAGE after printing a
 * usage error, or -1 after printing --help (the command then exits 0). */
typedef int (*cli_optfn)(int opt, const char *arg, void *ctx);
/* a's na options followed by b's (ended by a zero entry), zero-terminated;
 * the caller frees it.  NULL when out of memory. */
struct option *cli_options_join(const struct option *a, size_t na,
                                const struct option *b);

int cli_parse(const char *cmd, int argc, char **argv,
              const struct option *extra, struct cli_common *c, cli_optfn fn,
              void *ctx, int *first);

#endif
