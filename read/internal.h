/* The reader layer's private interface: decoded text, the table an export
 * parses into, the format modules, and the hooks by which the importer
 * builds a dataset.  Nothing outside read/ includes this. */
#ifndef MATFIT_READ_INTERNAL_H
#define MATFIT_READ_INTERNAL_H

#include <stddef.h>

#include "matfit/dataset.h"
#include "matfit/error.h"
#include "matfit/import.h"

/* ---- numbers (read/number.c) --------------------------------------- */

/* The number that starts at s (no leading blank), read up to end at most:
 * returns the first byte after it with *out its value, exactly as strtod
 * rounds it in the C locale (a value past DBL_MAX is +-inf: the caller
 * decides), or NULL when no number starts there (or no memory was to be
 * had for a long one's copy), *out unchanged. */
const char *mf_number_scan(const char *s, const char *end, double *out);
/* A decimal number as the contract writes it (digits, '.', exponent);
 * 0, -1 not a number, -2 not finite.  Leading and trailing blanks allowed. */
int mf_number_parse(const char *s, size_t len, double *out);
/* The same with `dec` as the decimal mark ('.' or ','). */
int mf_number_parse_dec(const char *s, size_t len, char dec, double *out);

/* ---- the contract reader, piece by piece (read/dataset.c) ---------- */

/* A contract file read as it arrives, so that a large one needs no copy of
 * itself in memory: alloc, feed its bytes piece by piece (each call takes
 * the whole lines it is given; the caller keeps the rest and gives it again
 * with what follows), then finish with the last bytes.  `size` is the
 * file's length when known (0: not), which sizes the columns once. */
typedef struct mf_contract_reader mf_contract_reader;
/* MF_OK with *out the reader (mf_contract_reader_free), or MF_ENOMEM. */
int mf_contract_reader_alloc(const char *name, unsigned flags, size_t size,
                             mf_contract_reader **out, mf_error *err);
/* Parses the whole lines of buf[0, len); *used the bytes taken.  Returns
 * MF_OK or the failure naming the file and line (and every later call
 * returns it again). */
int mf_contract_reader_feed(mf_contract_reader *rd, const char *buf, size_t len,
                            size_t *used, mf_error *err);
/* The last bytes (a final line without '\n' included), the kind's checks;
 * MF_OK with *out the dataset, else err.  Frees rd either way. */
int mf_contract_reader_finish(mf_contract_reader *rd, const char *rest, size_t len,
                              mf_dataset **out, mf_error *err);
/* A reader abandoned before finish (NULL: nothing). */
void mf_contract_reader_free(mf_contract_reader *rd);

/* ---- decoded text (read/text.c) ------------------------------------- */

/* A file decoded to UTF-8 and split into lines.  Every LF, CRLF or bare CR
 * ends one line, so line i (0-based) is the file's line i + 1 whatever its
 * line ends. */
struct mf_text {
    char *buf;            /* the decoded text, lines NUL-terminated in place */
    char *own;            /* what mf_text_free frees (NULL: buf is the caller's) */
    size_t nlines;
    char **line;          /* nlines pointers into buf */
    size_t *len;          /* their lengths */
    const char *encoding; /* static string */
};
/* 1 when the n bytes are valid UTF-8 (ASCII included), else 0. */
int mf_text_is_utf8(const char *s, size_t n);
/* Decodes len bytes; MF_OK or MF_ENOMEM/MF_EINPUT (a NUL in 8-bit text). */
int mf_text_decode(const char *name, const char *bytes, size_t len,
                   struct mf_text *t, mf_error *err);
/* The same where bytes are the caller's scratch (writable, a NUL's room
 * after len, outliving t): UTF-8 is cut into lines in place, no copy. */
int mf_text_decode_scratch(const char *name, char *bytes, size_t len, struct mf_text *t,
                           mf_error *err);
/* A reading flag of the importer's own: the buffer given is its scratch. */
#define MF_READ_SCRATCH (1u << 30)
void mf_text_free(struct mf_text *t);
/* The bytes as one UTF-8 buffer (line ends kept) in *out, freed by the
 * caller, when they are UTF-16 or 8-bit text, *encoding naming what they
 * were; *out NULL when they are UTF-8 already (or hold NUL bytes, which
 * mf_text_decode refuses).  MF_OK or MF_ENOMEM. */
/* The message of a UTF-16 file that lost a byte (mf_text_to_utf8's
 * MF_EINPUT); returns MF_EINPUT. */
int mf_text_damaged(const char *name, size_t len, mf_error *err);
/* MF_OK, MF_ENOMEM, or MF_EINPUT for UTF-16 of an odd length. */
int mf_text_to_utf8(const char *bytes, size_t len, char **out, size_t *olen,
                    const char **encoding);
/* The bytes in the named encoding (--encoding GBK: iconv's names) as one
 * UTF-8 buffer in *out (the caller's).  MF_OK; MF_EINPUT with err naming
 * the file and the line of the first byte the encoding does not hold, or
 * an encoding iconv does not know; MF_ENOMEM. */
int mf_text_iconv(const char *name, const char *bytes, size_t len, const char *encoding,
                  char **out, size_t *olen, mf_error *err);

/* ---- the table an export parses into (read/table.c) ------------------ */

struct mf_tmeta {
    char *key, *value;
    long line;
};
struct mf_tcol {
    char *name, *unit;  /* as written, unit "" when none */
    double *v;          /* NAN where a cell is empty or not a number */
    long bad_line;      /* the first line whose cell is not a number, or 0 */
    char *bad_text;     /* that cell */
};
struct mf_table {
    const char *name;        /* the file, for messages */
    const char *format;      /* static: the module's name */
    const char *kind;        /* static or NULL: the kind the format says */
    char delimiter, decimal;
    char thousands;          /* the grouping mark (0: a well-formed one) */
    struct mf_tmeta *meta;
    size_t nmeta, capmeta;
    struct mf_tcol *cols;
    size_t ncols;
    size_t nrows, caprows;
    long *row_line;
    int *marker;             /* per row: a block or segment id, or NULL */
    long header_line;
    char note[256];          /* what the module noticed, for `info` */
    int skip_bad_rows;       /* the reading option: a line inside the
                              * table that is not a row is left out */
    long want_header;        /* mf_read_opts.header_line: 0 found, N the
                              * names row's line, -1 none */
    long want_data;          /* mf_read_opts.data_line: 0 found, N the
                              * first row's line */
};

void mf_table_free(struct mf_table *tb);
/* Adds metadata (copied); a key already present is kept, not replaced. */
int mf_table_meta(struct mf_table *tb, const char *key, const char *value,
                  long line);
int mf_table_meta_n(struct mf_table *tb, const char *key, size_t klen,
                    const char *value, size_t vlen, long line);
const char *mf_table_meta_get(const struct mf_table *tb, const char *key);
/* Sets the columns from names (and units, NULL or "" for none); a name of
 * the form "Name (unit)", "Name [unit]" or "Name/unit" is split unless a
 * unit is given. */
int mf_table_columns(struct mf_table *tb, size_t n, char *const *names,
                     char *const *units, long header_line);

/* Fields of a line split by delim (' ' for runs of blanks); quotes "..."
 * group a field and are removed.  At most max fields; returns the count
 * (more than max when the line has more: then only max are stored).  The
 * line is modified in place (fields are NUL-terminated within it). */
size_t mf_split(char *line, char delim, char **field, size_t max);
/* Non-zero when fields f[0..n) make a data row: at least two numbers
 * (either decimal mark), and numbers in at least two thirds of them (a
 * time stamp or a label column may stand beside them). */
int mf_data_fields(char *const *f, size_t n);
/* Non-zero when the line splits into at least min fields that are all
 * numbers with decimal mark dec (dec 0: either). */
int mf_line_numeric(const char *line, char delim, char dec, size_t min);

/* The shared row loop: lines [a, b) become rows of the table's columns,
 * split by tb->delimiter (set by the module) with decimal mark tb->decimal
 * (0: decided here
 * from the cells, or an error saying --decimal decides).  A blank line is
 * skipped; a line that does not start with a number ends the rows when
 * stop_at_text is set (its index in *end), otherwise it is an error;
 * marker, when non-negative, is stored for every row.  A row with fewer
 * fields than columns is a located error. */
int mf_table_rows(struct mf_table *tb, const struct mf_text *t, size_t a,
                  size_t b, int stop_at_text, int marker, size_t *end,
                  mf_error *err);
/* Splits "Name (unit)" etc. into fresh strings. */
void mf_name_unit(const char *s, char **name, char **unit);

/* A segment number from a column's value (-1 where it is not one). */
static inline int mf_marker_of(double v)
{
    return v == v && v > -1e9 && v < 1e9 ? (int)v : -1;
}

/* Segment markers from the values of the named column (a NETZSCH
 * Segment, a Bluehill Total Cycle Count), where the table has it. */
void mf_table_markers_from(struct mf_table *tb, const char *column);

/* ---- the format modules (read/fmt_*.c) ------------------------------ */

struct mf_format {
    const char *name;
    /* How sure the module is that this is its format, 0 (not) to 100. */
    int (*detect)(const struct mf_text *t);
    /* Fills tb (name, format already set) from t.
     * Inputs:  t the export's lines (UTF-8); tb->delimiter/decimal the
     *          user's choice on entry
     * Returns: MF_OK; MF_EINPUT with err naming the file and line (the
     *          caller frees tb either way), MF_ENOMEM. */
    int (*parse)(const struct mf_text *t, struct mf_table *tb, mf_error *err);
};
extern const struct mf_format mf_fmt_ta, mf_fmt_netzsch, mf_fmt_setaram,
    mf_fmt_mettler, mf_fmt_perkinelmer, mf_fmt_dil, mf_fmt_zwick,
    mf_fmt_instron, mf_fmt_mts, mf_fmt_generic;

struct mf_keymap {
    const char *src, *dst;
};

/* The generic layout, which most modules reuse: a preamble of "key value"
 * or "key: value" lines, a names row (with units, or a units row after
 * it), then numeric rows (several blocks of the same width become marked
 * blocks); trailer lines after the data are left.  keymap translates the
 * preamble's keys (NULL: the generic English table only); units_default,
 * NULL-terminated pairs {name, unit}, gives units the header leaves out. */
struct mf_generic_cfg {
    const struct mf_keymap *keymap;
    const char *const *units_default;
    size_t skip_lines;      /* lines at the top that are not key/value */
};
int mf_generic_parse(const struct mf_text *t, struct mf_table *tb,
                     const struct mf_generic_cfg *cfg, mf_error *err);
/* The longest run of numeric lines [*a, *b) by delimiter d (0: the best
 * delimiter, returned; never ',' when dec is ','); 0 when none has two
 * fields. */
char mf_find_data(const struct mf_text *t, size_t from, char d, char dec, size_t *a,
                  size_t *b);
/* The generic English key table (thickness, width, mass, ...). */
extern const struct mf_keymap mf_keys_common[];

/* Translation of an export's header keys onto the contract's metadata:
 * src is matched case-insensitively (a trailing '*' matches any tail);
 * dst a contract key; a number with a unit in the value, or the entry's
 * unit, is converted to the unit dst names (mf_unit_factor). */
/* Applies map to every table metadata entry, adding the contract keys. */
void mf_table_translate(struct mf_table *tb, const struct mf_keymap *map);

/* ---- units (read/units.c) -------------------------------------------- */

/* A --map entry's @UNIT (read/map.c): MF_OK when unit is one the contract
 * column canon can be in, else MF_EINVAL with err naming the entry. */
int mf_map_unit_check(const char *entry, const char *canon, const char *unit, mf_error *err);

/* scale and offset that turn a value in `unit` into the unit of the
 * contract name `canon` (e.g. "temperature_C", "mass_mg"); 0 on success,
 * -1 when the units are not of one dimension, +1 when the conversion needs
 * a quantity the caller must supply (per mass, relative length). */
int mf_unit_factor(const char *unit, const char *canon, double *scale,
                   double *offset);
/* The dimension a unit names: "temperature", "time", "power", "specific
 * power", "length", "relative", "force", "stress", "resistance", "current",
 * "voltage", "mass", "rate", "pressure", "angle", or NULL. */
const char *mf_unit_dimension(const char *unit);

/* ---- segments (read/segment.c) --------------------------------------- */

/* Segments of the rows: runs of equal marker where given, each divided by
 * the channel T where there is one: heating, cooling and isothermal runs
 * of a temperature, or (strain set) loading, unloading and hold runs of a
 * strain or extension (x: time, or NULL for the row index), judged
 * against the channel's own noise.  *seg is allocated; its first_line and
 * last_line are -1, for the caller to set from its rows. */
int mf_segments_find(const double *T, const double *x, const int *marker, size_t n,
                     int strain, mf_segment **seg, size_t *nseg);

/* ---- the dataset's builder hooks (read/dataset.c) ------------------- */

mf_dataset *mf_dataset_new(const char *path, const char *kind);
int mf_dataset_add_meta(mf_dataset *ds, const char *key, const char *value,
                        long line);
/* Replaces the value of key if present, else adds it. */
int mf_dataset_set_meta(mf_dataset *ds, const char *key, const char *value,
                        long line);
/* Takes v (nrows values, malloc'd) as a column read by the kind. */
int mf_dataset_add_column(mf_dataset *ds, const char *name, double *v);
/* Takes row_line (n entries, malloc'd); header_line for messages. */
void mf_dataset_set_rows(mf_dataset *ds, size_t n, long *row_line,
                         long header_line);
/* Reverses the order of the rows. */
void mf_dataset_reverse_rows(mf_dataset *ds);
/* Keeps rows [a, b] only. */
void mf_dataset_keep_rows(mf_dataset *ds, size_t a, size_t b);
/* The kind's checks (keys, columns, rows) as the contract reader does. */
int mf_dataset_validate(mf_dataset *ds, mf_error *err);
/* The source description: taken by the dataset. */
/* The SHA-256 of the bytes the dataset was read from (hex, 64 digits). */
void mf_dataset_set_sha256(mf_dataset *ds, const char hex[65]);
struct mf_source_owned;
void mf_dataset_set_source(mf_dataset *ds, struct mf_source_owned *src);
const char *mf_source_str(struct mf_source_owned *s, const char *str);

struct mf_source_owned {
    mf_source pub;
    mf_source_col *cols;
    mf_segment *segs;
    char **strings;   /* everything the description points at */
    size_t nstrings;
};
void mf_source_free(struct mf_source_owned *s);

#endif
