/* matfit — reading instrument exports as recorded (docs/FORMATS.md, "Instrument
 * exports").
 *
 * mf_dataset_open reads a file of the contract exactly as mf_dataset_read
 * does, and any other file by mapping it onto the contract: the encoding
 * (UTF-8, UTF-16 with BOM, Latin-1/CP1252), the line ends (LF, CRLF, bare CR),
 * the format (detected by content: TA Instruments, NETZSCH Proteus, Setaram,
 * Mettler STARe, PerkinElmer Pyris, DIL 805, ZwickRoell testXpert, Instron
 * Bluehill, MTS TestSuite, generic delimited text), the delimiter and decimal
 * mark, metadata, columns with their units, and segments.  What an export
 * lacks comes from the options or from a sidecar FILE.meta beside it.
 *
 * The dataset that results is an ordinary mf_dataset: the fits never know
 * where it came from; mf_dataset_source describes how it was read.
 */
#ifndef MATFIT_IMPORT_H
#define MATFIT_IMPORT_H

#include <stddef.h>
#include "matfit/dataset.h"
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the user supplies (the --kind, --meta, --map, --delimiter, --decimal
 * and --segment options); every field may be left zero.  The strings are
 * the caller's and are only read during mf_dataset_open. */
typedef struct mf_read_opts {
    const char *kind;          /* test kind where the file does not say */
    const char *const *meta;   /* "key=value": supplies or overrides */
    size_t nmeta;
    const char *const *map;    /* "NAME=HEADER", "NAME=HEADER*F", "NAME=HEADER/F" */
    size_t nmap;
    char delimiter;            /* 0: sniffed; ',', ';', '\t' or ' ' (whitespace) */
    char decimal;              /* 0: sniffed; '.' or ',' */
    char thousands;            /* 0: a well-formed grouping by the mark that
                                * is not the decimal one ("1,004.80328") is
                                * read; ',', '.', ' ' or '\'' the grouping
                                * mark of every number */
    const char *segment;       /* NULL: the kind's default; "N" (1-based),
                                * "heating", "cooling", "last-heating", "all" */
    int no_sidecar;            /* do not read FILE.meta */
    int skip_bad_rows;         /* a line inside a table that is not a row is
                                * left out and said, not an error */
    size_t max_bytes;          /* 0: MF_READ_MAX_BYTES; a larger file is refused */
    const char *const *meta_from; /* "KEY=REGEX": metadata from the lines above
                                * the table (its first group; --meta wins) */
    size_t nmeta_from;
    const char *encoding;      /* NULL: detected (UTF-8, UTF-16 by its BOM,
                                * else CP1252); an iconv name (GBK) */
    const char *kind_hint;     /* the kind the caller expects (a fit command's:
                                * mf_fitset_run sets it), taken where neither
                                * kind, the file, its sidecar nor its columns
                                * tell, and said */
    long header_line;          /* 0: found; N >= 1: the names row is line N
                                * (1-based; a units row may follow it);
                                * -1: the table has no names row (#1..#N) */
    long data_line;            /* 0: found; N >= 1: the table's first row is
                                * line N.  Either one reads the file as
                                * delimited text from there, whatever
                                * instrument's it looks like */
} mf_read_opts;

/* Reading options that own their strings, set by the CLI's option names
 * (without "--"): "kind", "meta" and "map" (repeatable: each call adds
 * one), "delimiter", "decimal", "segment", "no-sidecar" (a flag: NULL or
 * "1"), "max-bytes".  mf_read_config_alloc: NULL when out of memory;
 * mf_read_config_set: MF_OK, or MF_EINVAL with the option and what it
 * takes in err (c unchanged); mf_read_config_opts: the options, valid
 * until c is changed or freed. */
typedef struct mf_read_config mf_read_config;
#define MF_READ_OPTIONS                                                                   \
    "kind meta map delimiter decimal thousands encoding meta-from recipe segment no-sidecar " \
    "skip-bad-rows max-bytes header-line data-line"
mf_read_config *mf_read_config_alloc(void);
void mf_read_config_free(mf_read_config *c);
int mf_read_config_set(mf_read_config *c, const char *name, const char *value, mf_error *err);
const mf_read_opts *mf_read_config_opts(const mf_read_config *c);

/* ---- import recipes (read/recipe.c; docs/FORMATS.md, "Import recipes") -- */

/* Applies the recipe at path to c, as its options would be given one by
 * one: {"matfit_recipe": 1, "files": GLOB, "kind", "encoding",
 * "delimiter", "decimal", "thousands", "header_line" (N or "none"),
 * "data_line", "segment", "skip_bad_rows", "columns": {CONTRACT: HEADER |
 * N | {"column": HEADER or N, or "pattern": REGEX; "unit": U; "factor":
 * F}}, "meta": {KEY: VALUE}, "meta_from": {KEY: REGEX}}.  MF_EINPUT with
 * err naming the file (and line, for JSON that is not) and the key for an
 * unknown key or a value the option refuses; c keeps what was applied
 * before the failure.  mf_read_config_recipe_mem: the same from a buffer
 * (name for messages). */
int mf_read_config_recipe(mf_read_config *c, const char *path, mf_error *err);
int mf_read_config_recipe_mem(mf_read_config *c, const char *name, const char *buf, size_t len,
                              mf_error *err);
/* The recipe that reads ds as it was read with o (the kind, encoding,
 * delimiter, decimal and grouping marks, every contract column bound to
 * the export's, the metadata the options gave), as JSON text (free); NULL
 * when out of memory.  Read with it, the file gives the same dataset. */
char *mf_dataset_recipe(const mf_dataset *ds, const mf_read_opts *o);
/* The recipe in dir ("*.recipe.json", in name order) whose "files" glob
 * matches the file name base: MF_OK with *path a new string (free) or
 * NULL when none matches; MF_EINPUT with err naming a recipe there that
 * is not valid JSON (a recipe is never skipped silently), MF_ENOMEM. */
int mf_recipe_find(const char *dir, const char *base, char **path, mf_error *err);

/* The largest raw file read unless mf_read_opts.max_bytes says otherwise
 * (--max-bytes): a runaway file (a device, a log left running) is refused,
 * not read until memory runs out. */
#define MF_READ_MAX_BYTES ((size_t)1 << 30)

/* Flags beyond those of mf_dataset_read. */
enum {
    /* Read and map as far as possible without checking the kind's required
     * keys and columns (for `matfit info`): mf_dataset_missing then says
     * what is still missing. */
    MF_READ_LENIENT = 1u << 8,
    /* hash the file's bytes as they are read (mf_dataset_sha256 then needs
     * no second reading: the parameter file's provenance) */
    MF_READ_SHA256 = 1u << 9
};

/* Reads path (a contract file or an instrument export; a regular file: a
 * FIFO or a device is refused before it is opened) into *out, owned by
 * the caller (mf_dataset_free).  opts may be NULL.  On error nothing is
 * allocated and err names the file, the line and what was expected; an
 * unrecognised file names the formats tried and the options that would
 * make it readable. */
int mf_dataset_open(const char *path, const mf_read_opts *opts, unsigned flags,
                    mf_dataset **out, mf_error *err);
/* The same from memory; name stands for the file (no sidecar is read). */
int mf_dataset_open_mem(const char *name, const char *buf, size_t len,
                        const mf_read_opts *opts, unsigned flags,
                        mf_dataset **out, mf_error *err);

/* How a dataset was read (all strings owned by the dataset). */
typedef struct mf_source_col {
    const char *contract;  /* the contract column, e.g. "heat_flow_mW" */
    const char *header;    /* the export's column as written ("" if derived) */
    const char *unit;      /* the export's unit ("" if none) */
    const char *how;       /* the conversion, e.g. "x 1000" or "force/area" */
    const char *assumed;   /* the unit taken where the export states none
                            * (the contract's, e.g. "mW"), else NULL */
} mf_source_col;

typedef struct mf_segment {
    size_t first, last;    /* rows of the whole file, inclusive, 0-based */
    long first_line, last_line;
    const char *type;      /* "heating", "cooling", "isothermal", "block" */
    double from, to;       /* the temperature (or marker) at its ends */
} mf_segment;

typedef struct mf_source {
    const char *format;    /* "contract", "TA Instruments", ... */
    const char *encoding;  /* "UTF-8", "UTF-16LE", "Latin-1/CP1252" */
    char delimiter;        /* as found: ',', ';', '\t', ' ' (whitespace) */
    char decimal;
    const char *sidecar;   /* the FILE.meta read, or NULL */
    size_t ncols;
    const mf_source_col *cols;
    size_t nsegments;
    const mf_segment *segments;
    int segment_used;      /* 0-based index of the one read, -1: all rows */
    int segment_chosen;    /* the user chose it (--segment), not the kind's
                            * default: a uniaxial fit then takes it whole */
    const char *note;      /* what the reader decided, e.g. the segment */
} mf_source;

/* NULL for a dataset read by mf_dataset_read. */
const mf_source *mf_dataset_source(const mf_dataset *ds);

/* The mapping of contract column col where its unit was assumed (the
 * export states none and no --map factor was given), else NULL; owned by
 * the dataset. */
const mf_source_col *mf_dataset_assumed_unit(const mf_dataset *ds, const char *col);

/* After MF_READ_LENIENT: MF_OK when the kind's keys and columns are all
 * there, else MF_EINPUT with what is missing in err. */
int mf_dataset_missing(mf_dataset *ds, mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
