/* matfit front end: the shared driver of every fit command (the fit
 * kinds of pipeline/, the parameter file of params/). */
#ifndef MATFIT_CLI_FIT_H
#define MATFIT_CLI_FIT_H

#include "cli_read.h"
#include "matfit/fitkind.h"

/* ---- the shared driver of every fit command ------------------------ */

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
    "  -h, --help            this help\n"                                       \
    "A file that cannot be read or fitted is said and the others' results\n"   \
    "shown (--json: it in \"errors\"); exit 1 and nothing written.\n"

/* Runs a fit command: options (common ones, --write-params FILE,
 * --material, --batch, plus `extra` handled by fn), every file, reports,
 * parameter file.  Exit code as the CLI conventions say. */
int cli_run_fits(const mf_fitkind *k, int argc, char **argv,
                 const struct option *extra, cli_optfn fn, void *opts);

#endif
