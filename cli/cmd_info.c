/* matfit info FILE...: validate raw files against FORMATS.md and say what
 * they hold. */
#include "cli.h"

#include <math.h>

#include "matfit/dataset.h"
#include "matfit/import.h"
#include "matfit/report.h"

const char cmd_info_usage[] =
    "Usage: matfit info [OPTIONS] FILE...\n"
    "Validate each raw file against the FORMATS.md v1 contract for its kind\n"
    "(known test, required keys and columns, at least the rows the kind\n"
    "needs) and print what it holds: kind, metadata, columns, rows, ranges.\n"
    "An instrument export is read as recorded: the format detected, its\n"
    "encoding, delimiter and decimal mark, the metadata found, each contract\n"
    "column with the export's column and unit it comes from, the segments,\n"
    "and what is still missing (then the exit status is 1).\n"
    "\n"
    CLI_READ_USAGE
    "  --json        machine-readable output\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n"
    "\n"
    "Exit status: 0 all files valid, 1 any file invalid, 2 bad usage.\n";

static json_t *describe_json(const mf_dataset *ds)
{
    json_t *meta = json_object(), *cols = json_array();
    for (size_t i = 0; i < mf_dataset_nmeta(ds); i++)
        json_object_set_new(meta, mf_dataset_meta_key(ds, i),
                            json_string(mf_dataset_meta_value(ds, i)));
    for (size_t j = 0; j < mf_dataset_ncols(ds); j++) {
        json_t *c = json_pack("{s:s, s:b}", "name", mf_dataset_colname(ds, j),
                              "read", mf_dataset_col_is_read(ds, j));
        json_array_append_new(cols, c);
    }
    return json_pack("{s:s, s:s, s:I, s:I, s:o, s:o}", "file",
                     mf_dataset_path(ds), "test", mf_dataset_kind(ds), "rows",
                     (json_int_t)mf_dataset_rows(ds), "header_line",
                     (json_int_t)mf_dataset_header_line(ds), "metadata", meta,
                     "columns", cols);
}

static const char *delim_name(char d)
{
    return d == '\t' ? "tab" : d == ' ' ? "blanks" : d == ';' ? "';'" : d == ',' ? "','" : "'|'";
}

/* How an export was read: format, encoding, mapping, segments. */
static void describe_source(const mf_dataset *ds, json_t *doc, FILE *fp, int json)
{
    const mf_source *s = mf_dataset_source(ds);
    if (!s)
        return;
    char dec[2] = {s->decimal ? s->decimal : '.', 0};
    json_t *src = json_pack("{s:s, s:s, s:s, s:s}", "format", s->format, "encoding",
                            s->encoding ? s->encoding : "", "delimiter",
                            delim_name(s->delimiter), "decimal", dec);
    if (s->sidecar)
        json_object_set_new(src, "sidecar", json_string(s->sidecar));
    if (s->note)
        json_object_set_new(src, "note", json_string(s->note));
    json_t *map = json_array(), *segs = json_array();
    for (size_t k = 0; k < s->ncols; k++)
        json_array_append_new(map, json_pack("{s:s, s:s, s:s, s:s}", "column",
                                             s->cols[k].contract, "from", s->cols[k].header,
                                             "unit", s->cols[k].unit, "conversion",
                                             s->cols[k].how));
    for (size_t k = 0; k < s->nsegments; k++) {
        const mf_segment *g = &s->segments[k];
        json_array_append_new(segs, json_pack("{s:I, s:s, s:I, s:I, s:o, s:o, s:b}", "segment",
                                              (json_int_t)k + 1, "type", g->type,
                                              "first_line", (json_int_t)g->first_line,
                                              "last_line", (json_int_t)g->last_line, "from",
                                              mf_json_num(g->from), "to", mf_json_num(g->to),
                                              "used", s->segment_used == (int)k));
    }
    json_object_set_new(src, "mapping", map);
    json_object_set_new(src, "segments", segs);
    json_object_set_new(doc, "source", src);
    if (json)
        return;
    fprintf(fp, "  format: %s; encoding %s; delimiter %s; decimal mark '%s'\n", s->format,
            s->encoding ? s->encoding : "?", delim_name(s->delimiter), dec);
    if (s->sidecar)
        fprintf(fp, "  sidecar: %s\n", s->sidecar);
    for (size_t k = 0; k < s->ncols; k++)
        fprintf(fp, "  %-22s <- %s%s%s%s%s%s%s\n", s->cols[k].contract,
                s->cols[k].header[0] ? "'" : "", s->cols[k].header[0] ? s->cols[k].header : "(derived)",
                s->cols[k].header[0] ? "'" : "", s->cols[k].unit[0] ? " in " : "",
                s->cols[k].unit, s->cols[k].how[0] ? ", " : "", s->cols[k].how);
    if (s->nsegments > 1) {
        fprintf(fp, "  segments: %zu\n", s->nsegments);
        for (size_t k = 0; k < s->nsegments; k++) {
            const mf_segment *g = &s->segments[k];
            fprintf(fp, "  %c%3zu %-10s lines %ld-%ld", s->segment_used == (int)k ? '*' : ' ',
                    k + 1, g->type, g->first_line, g->last_line);
            if (g->from == g->from)
                fprintf(fp, ", %.4g -> %.4g", g->from, g->to);
            fputc('\n', fp);
        }
    }
    if (s->note)
        fprintf(fp, "  read: %s\n", s->note);
}

static void add_ranges(mf_dataset *ds, json_t *doc, FILE *fp, int json)
{
    json_t *cols = json_object_get(doc, "columns");
    size_t n = mf_dataset_rows(ds);
    for (size_t j = 0; j < mf_dataset_ncols(ds); j++) {
        const char *name = mf_dataset_colname(ds, j);
        if (!mf_dataset_col_is_read(ds, j)) {
            if (!json)
                fprintf(fp, "  %-22s (not used by test = %s)\n", name,
                        mf_dataset_kind(ds));
            continue;
        }
        const double *v = mf_dataset_column(ds, name, NULL);
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t i = 0; i < n; i++) {
            if (v[i] < lo)
                lo = v[i];
            if (v[i] > hi)
                hi = v[i];
        }
        json_t *c = json_array_get(cols, j);
        json_object_set_new(c, "min", mf_json_num(lo));
        json_object_set_new(c, "max", mf_json_num(hi));
        if (!json)
            fprintf(fp, "  %-22s %.6g .. %.6g\n", name, lo, hi);
    }
}

static int info_opt(int opt, const char *arg, void *ctx)
{
    (void)ctx;
    int h = cli_read_handle("info", opt, arg);
    return h >= 0 ? h : CLI_USAGE;
}

int cmd_info(int argc, char **argv)
{
    struct cli_common c;
    int first;
    static const struct option extra[] = {CLI_READ_LONGOPTS, {0, 0, 0, 0}};
    int rc = cli_parse("info", argc, argv, extra, &c, info_opt, NULL, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("info", "no input files");
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK)
        return rc;
    json_t *all = json_array();
    int bad = 0;
    for (int i = first; i < argc; i++) {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        if (cli_open(argv[i], MF_READ_LENIENT, &ds, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        json_t *d = describe_json(ds);
        mf_error miss = {0};
        int missing = mf_dataset_source(ds) && mf_kind_known(mf_dataset_kind(ds)) &&
                      mf_dataset_missing(ds, &miss) != MF_OK;
        if (!c.json) {
            fprintf(out.fp, "%s: test = %s, %zu rows (header on line %ld)\n",
                    mf_dataset_path(ds), mf_dataset_kind(ds),
                    mf_dataset_rows(ds), mf_dataset_header_line(ds));
            for (size_t k = 0; k < mf_dataset_nmeta(ds); k++)
                fprintf(out.fp, "  # %s = %s\n", mf_dataset_meta_key(ds, k),
                        mf_dataset_meta_value(ds, k));
        }
        describe_source(ds, d, out.fp, c.json);
        add_ranges(ds, d, out.fp, c.json);
        if (!mf_kind_known(mf_dataset_kind(ds))) {
            if (!c.json)
                fprintf(out.fp, "  test = %s is not a matfit test kind: read, not fitted\n",
                        mf_dataset_kind(ds));
        }
        if (missing) {
            json_object_set_new(d, "missing", json_string(miss.msg));
            cli_msg("%s", miss.msg);
            bad = 1;
        }
        json_array_append_new(all, d);
        mf_dataset_free(ds);
    }
    if (c.json && !bad)
        cli_json(out.fp, json_incref(all));
    json_decref(all);
    return cli_out_close(&out, !bad);
}
