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
        {"json", no_argument, NULL, 'J'}, {"help", no_argument, NULL, 'h'}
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

/* ---- reading raw files: the options every reading command shares ---- */
#include "matfit/dataset.h"
#include "matfit/import.h"

/* --kind, --meta, --map, --delimiter, --decimal, --segment, --no-sidecar:
 * what an export lacks (docs/FORMATS.md).  The strings are argv's. */
struct cli_read {
    mf_read_opts o;        /* a copy of cfg's, refreshed after each option */
    mf_read_config *cfg;   /* the library's, owning the strings */
};
/* Adds metadata key=value (copied) to the global reading options, as a
 * --meta would: for a command's own options that are metadata (modulus
 * --machine-stiffness).  CLI_OK or CLI_USAGE (printed) when out of memory. */
int cli_read_add_meta(const char *cmd, const char *key, const char *value);
#define CLI_READ_LONGOPTS                                                      \
    {"kind", required_argument, NULL, 0x101},                                  \
        {"meta", required_argument, NULL, 0x102},                              \
        {"map", required_argument, NULL, 0x103},                               \
        {"delimiter", required_argument, NULL, 0x104},                         \
        {"decimal", required_argument, NULL, 0x105},                           \
        {"segment", required_argument, NULL, 0x106},                           \
        {"no-sidecar", no_argument, NULL, 0x107},                              \
        {"max-bytes", required_argument, NULL, 0x108},                         \
        {"skip-bad-rows", no_argument, NULL, 0x109}
#define CLI_READ_NOPTS 9
/* The usage lines of those options. */
#define CLI_READ_USAGE                                                           \
    "  --kind KIND           the test kind where an export does not say it\n"  \
    "  --meta KEY=VALUE      supply or override metadata (repeatable)\n"       \
    "  --map NAME=HEADER[*F|/F]  bind a contract column to an export's\n"     \
    "                        column, scaled by F (repeatable)\n"               \
    "  --delimiter C         , ; tab or space, where sniffing cannot decide\n" \
    "  --decimal , | .       the decimal mark, where the numbers cannot tell\n"\
    "  --segment N|heating|cooling|last-heating|all\n"                         \
    "                        which segment of the file (DSC, TMA: the last\n"  \
    "                        heating by default)\n"                             \
    "  --no-sidecar          do not read FILE.meta beside a file\n"            \
    "  --skip-bad-rows       leave out (and say) a line inside a table that is\n" \
    "                        not a row, instead of refusing the file\n"        \
    "  --max-bytes N         read files up to N bytes (default 1 GiB)\n"
/* Handles a reading option: 1 handled, 0 not one of them, CLI_USAGE (after
 * printing) for a bad value. */
int cli_read_opt(struct cli_read *r, const char *cmd, int opt, const char *arg);
void cli_read_free(struct cli_read *r);
/* The reading options as argv words (for the batch's child commands):
 * appends to argv at *argc, at most max words. */
void cli_read_argv(const struct cli_read *r, char **argv, int *argc, int max);
/* The reading options of the command being run (empty for a command that
 * takes none); cli_parse clears them. */
extern struct cli_read cli_read_global;
/* Reads a raw file with those options (mf_dataset_open). */
int cli_open(const char *path, unsigned flags, mf_dataset **ds, mf_error *err);
/* Handles a reading option into cli_read_global: CLI_OK, CLI_USAGE, or -1
 * when opt is not one of them. */
int cli_read_handle(const char *cmd, int opt, const char *arg);

/* ---- the shared driver of every fit command ------------------------ */
#include "matfit/dataset.h"
#include "matfit/fitkind.h"
#include "matfit/params.h"

/* The options every fit command shares, the end of its usage text. */
#define CLI_FIT_USAGE_TAIL                                                       \
    CLI_READ_USAGE                                                              \
    "  --material M, --batch B  for a new parameter file\n"                     \
    "  --json-out FILE       the JSON document as well, to FILE\n"             \
    "  --strict              a warning (an implausible value, a lack of fit)\n" \
    "                        fails the fit: exit 1, nothing written\n"         \
    "  --skip-unreadable     leave out a file that cannot be read (said;\n"    \
    "                        exit status 1)\n"                                 \
    "  --json                machine-readable output\n"                        \
    "  -o FILE               write the output to FILE (atomically)\n"          \
    "  -h, --help            this help\n"

/* Runs a fit command: options (common ones, --write-params FILE,
 * --material, --batch, plus `extra` handled by fn), every file, reports,
 * parameter file.  Exit code as the CLI conventions say. */
int cli_run_fits(const mf_fitkind *k, int argc, char **argv,
                 const struct option *extra, cli_optfn fn, void *opts);

/* Opens the parameter file to update (or a new one) and writes it back
 * atomically. */
int cli_params_load(const char *path, const char *material, const char *batch,
                    mf_params **P);




#endif
