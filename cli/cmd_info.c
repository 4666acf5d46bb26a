/* matfit info FILE...: validate raw files against FORMATS.md and say what
 * they hold. */
#include "cli.h"

#include <math.h>

#include "matfit/dataset.h"
#include "matfit/report.h"

const char cmd_info_usage[] =
    "Usage: matfit info [OPTIONS] FILE...\n"
    "Validate each raw file against the FORMATS.md v1 contract for its kind\n"
    "(known test, required keys and columns, at least the rows the kind\n"
    "needs) and print what it holds: kind, metadata, columns, rows, ranges.\n"
    "\n"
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

int cmd_info(int argc, char **argv)
{
    struct cli_common c;
    int first;
    int rc = cli_parse("info", argc, argv, NULL, &c, NULL, NULL, &first);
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
        if (mf_dataset_read(argv[i], 0, &ds, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        json_t *d = describe_json(ds);
        if (!c.json) {
            fprintf(out.fp, "%s: test = %s, %zu rows (header on line %ld)\n",
                    mf_dataset_path(ds), mf_dataset_kind(ds),
                    mf_dataset_rows(ds), mf_dataset_header_line(ds));
            for (size_t k = 0; k < mf_dataset_nmeta(ds); k++)
                fprintf(out.fp, "  # %s = %s\n", mf_dataset_meta_key(ds, k),
                        mf_dataset_meta_value(ds, k));
        }
        add_ranges(ds, d, out.fp, c.json);
        json_array_append_new(all, d);
        mf_dataset_free(ds);
    }
    if (c.json && !bad)
        cli_json(out.fp, json_incref(all));
    json_decref(all);
    return cli_out_close(&out, !bad);
}
