/* What a dataset is, as data (include/matfit/dataset.h: mf_dataset_describe):
 * `matfit info --json`, a binding's dataset. */
#include "matfit/dataset.h"

#include <jansson.h>
#include <math.h>

#include "matfit/import.h"
#include "matfit/json.h"

static const char *delim_name(char d)
{
    return d == '\t' ? "tab" : d == ' ' ? "blanks" : d == ';' ? "';'" : d == ',' ? "','" : "'|'";
}

/* How an export was read: format, encoding, mapping, segments. */
static json_t *source_json(const mf_source *s)
{
    char dec[2] = {s->decimal ? s->decimal : '.', 0};
    json_t *src = json_pack("{s:s, s:s, s:s, s:s}", "format", s->format, "encoding",
                            s->encoding ? s->encoding : "", "delimiter",
                            delim_name(s->delimiter), "decimal", dec);
    if (!src)
        return NULL;
    if (s->sidecar)
        json_object_set_new(src, "sidecar", json_string(s->sidecar));
    if (s->note)
        json_object_set_new(src, "note", json_string(s->note));
    json_t *map = json_array(), *segs = json_array();
    for (size_t k = 0; k < s->ncols; k++) {
        json_t *m = json_pack("{s:s, s:s, s:s, s:s}", "column", s->cols[k].contract, "from",
                              s->cols[k].header, "unit", s->cols[k].unit, "conversion",
                              s->cols[k].how);
        if (m && s->cols[k].assumed)
            json_object_set_new(m, "assumed_unit", json_string(s->cols[k].assumed));
        json_array_append_new(map, m);
    }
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
    return src;
}

json_t *mf_dataset_describe(mf_dataset *ds)
{
    json_t *meta = json_object(), *cols = json_array();
    size_t n = mf_dataset_rows(ds);
    for (size_t i = 0; i < mf_dataset_nmeta(ds); i++)
        json_object_set_new(meta, mf_dataset_meta_key(ds, i),
                            json_string(mf_dataset_meta_value(ds, i)));
    for (size_t j = 0; j < mf_dataset_ncols(ds); j++) {
        const char *name = mf_dataset_colname(ds, j);
        json_t *c = json_pack("{s:s, s:b}", "name", name, "read", mf_dataset_col_is_read(ds, j));
        const double *v = mf_dataset_col_is_read(ds, j) ? mf_dataset_column(ds, name, NULL)
                                                        : NULL;
        if (v) {
            double lo = HUGE_VAL, hi = -HUGE_VAL;
            for (size_t i = 0; i < n; i++) {
                lo = fmin(lo, v[i]);
                hi = fmax(hi, v[i]);
            }
            json_object_set_new(c, "min", mf_json_num(lo));
            json_object_set_new(c, "max", mf_json_num(hi));
        }
        json_array_append_new(cols, c);
    }
    json_t *d = json_pack("{s:s, s:s, s:I, s:I, s:o, s:o}", "file", mf_dataset_path(ds),
                          "test", mf_dataset_kind(ds), "rows", (json_int_t)n, "header_line",
                          (json_int_t)mf_dataset_header_line(ds), "metadata", meta,
                          "columns", cols);
    const mf_source *s = mf_dataset_source(ds);
    if (d && s)
        json_object_set_new(d, "source", source_json(s));
    return d;
}
