/* matfit front end: the reading options every command that reads raw
 * files shares (read/ room). */
#ifndef MATFIT_CLI_READ_H
#define MATFIT_CLI_READ_H

#include "cli.h"
#include "matfit/dataset.h"
#include "matfit/import.h"

/* ---- reading raw files: the options every reading command shares ---- */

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
        {"skip-bad-rows", no_argument, NULL, 0x109},                           \
        {"thousands", required_argument, NULL, 0x10a},                         \
        {"encoding", required_argument, NULL, 0x10b},                          \
        {"recipe", required_argument, NULL, 0x10c},                            \
        {"meta-from", required_argument, NULL, 0x10d},                         \
        {"header-line", required_argument, NULL, 0x10e},                       \
        {"data-line", required_argument, NULL, 0x10f}
#define CLI_READ_NOPTS 15
/* The usage lines of those options. */
#define CLI_READ_USAGE                                                           \
    "  --kind KIND           the test kind where an export does not say it\n"  \
    "  --meta KEY=VALUE      supply or override metadata (repeatable)\n"       \
    "  --map NAME=HEADER[*F|/F]  bind a contract column to an export's\n"     \
    "                        column, scaled by F (repeatable)\n"               \
    "  --delimiter C         , ; tab or space, where sniffing cannot decide\n" \
    "  --decimal , | .       the decimal mark, where the numbers cannot tell\n"\
    "  --thousands C         grouping mark: , . ' or space (default: , or .)\n" \
    "  --recipe R            an import recipe (docs/FORMATS.md)\n"            \
    "  --meta-from K=REGEX   metadata from a line above the table\n"          \
    "  --encoding NAME       GBK, SHIFT_JIS, CP1252... (default: detected)\n"  \
    "  --header-line N|none, --data-line N  where the table's names and rows are\n" \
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
/* The reading options of the command being run (empty for a command that
 * takes none); cli_parse clears them. */
extern struct cli_read cli_read_global;
/* Reads a raw file with those options (mf_dataset_open). */
int cli_open(const char *path, unsigned flags, mf_dataset **ds, mf_error *err);
/* Handles a reading option into cli_read_global: CLI_OK, CLI_USAGE, or -1
 * when opt is not one of them. */
int cli_read_handle(const char *cmd, int opt, const char *arg);

#endif
