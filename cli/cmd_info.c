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

static const char *delim_name(char d)
{
    return d == '\t' ? "tab" : d == ' ' ? "blanks" : d == ';' ? "';'" : d == ',' ? "','" : "'|'";
}

/* How an export was read (format, encoding, mapping, segments), said. */
static void say_source(const mf_dataset *ds, FILE *fp)
{
    const mf_source *s = mf_dataset_source(ds);
    if (!s)
        return;
    fprintf(fp, "  format: %s; encoding %s; delimiter %s; decimal mark '%c'\n", s->format,
            s->encoding ? s->encoding : "?", delim_name(s->delimiter),
            s->decimal ? s->decimal : '.');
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

/* Each column's range, from the library's description d. */
static void say_ranges(const mf_dataset *ds, json_t *d, FILE *fp)
{
    size_t j;
    json_t *c;
    json_array_foreach(json_object_get(d, "columns"), j, c)
    {
        const char *name = json_string_value(json_object_get(c, "name"));
        if (!json_is_true(json_object_get(c, "read")))
            fprintf(fp, "  %-22s (not used by test = %s)\n", name, mf_dataset_kind(ds));
        else
            fprintf(fp, "  %-22s %.6g .. %.6g\n", name,
                    json_number_value(json_object_get(c, "min")),
                    json_number_value(json_object_get(c, "max")));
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
        json_t *d = mf_dataset_describe(ds);
        if (!d) {
            cli_msg("%s: out of memory", argv[i]);
            mf_dataset_free(ds);
            bad = 1;
            continue;
        }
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
        if (!c.json) {
            say_source(ds, out.fp);
            say_ranges(ds, d, out.fp);
        }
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
