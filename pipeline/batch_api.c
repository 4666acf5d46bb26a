/* The batch for a program that does not share its structs (a binding):
 * options by name, the result as a document (include/matfit/batch.h). */
#include "matfit/batch.h"

#include <jansson.h>
#include <stdlib.h>
#include <string.h>

#include "kind.h"
#include "matfit/consistency.h"

mf_batch_options *mf_batch_options_alloc(void)
{
    mf_batch_options *o = malloc(sizeof *o);
    if (o)
        mf_batch_options_default(o);
    return o;
}

void mf_batch_options_free(mf_batch_options *o) { free(o); }

#define BATCH_OPTIONS                                                                      \
    "out material batch only default-material filler-fraction threads reports json "      \
    "diagnose detection-limits intervals actuator strict report png db"

int mf_batch_options_set(mf_batch_options *o, const char *name, const char *value,
                         mf_error *err)
{
    static const char *const strs[] = {"out", "material", "batch", "only",
                                       "default-material", "db"};
    const char **slot[] = {&o->out, &o->material, &o->batch, &o->only, &o->dflt, &o->db};
    for (size_t i = 0; i < sizeof strs / sizeof strs[0]; i++)
        if (strcmp(name, strs[i]) == 0) {
            *slot[i] = value;
            return MF_OK;
        }
    double v;
    int w;
    if (strcmp(name, "filler-fraction") == 0) {
        if (mf_opt_number(name, value, 0, 1, &v, err) != MF_OK || v == 1)
            return mf_fail(err, MF_EINVAL, "option '%s' takes a number in [0, 1), not '%s'",
                           name, value ? value : "");
        o->filler_fraction = v;
        return MF_OK;
    }
    if (strcmp(name, "threads") == 0) {
        if (mf_opt_word(name, value, "0|1|2", &w, err) != MF_OK)
            return MF_EINVAL;
        o->threads = w;
        return MF_OK;
    }
    static const char *const flags[] = {"reports",   "json",     "diagnose", "detection-limits",
                                        "intervals", "actuator", "strict",    "report", "png"};
    int *fslot[] = {&o->reports,   &o->json,     &o->diagnose, &o->detection_limits,
                    &o->intervals, &o->actuator, &o->strict,   &o->report, &o->png};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
        if (strcmp(name, flags[i]) == 0) {
            w = 1;
            if (value && mf_opt_word(name, value, "0|1", &w, err) != MF_OK)
                return MF_EINVAL;
            *fslot[i] = w;
            return MF_OK;
        }
    return mf_opt_unknown("batch", name, BATCH_OPTIONS, err);
}

void mf_batch_options_set_read(mf_batch_options *o, const mf_read_opts *ro) { o->read = ro; }

const mf_params *mf_batch_result_params(const mf_batch_result *r) { return r->params; }

/* One job: its kind, status, the set's failure and each file's. */
static json_t *job_json(const mf_batch_job *j)
{
    json_t *st = j->set ? mf_fitset_status_json(j->set) : NULL;
    json_t *files = st ? json_incref(json_object_get(st, "files")) : json_array();
    json_decref(st);
    int ran = j->set != NULL;
    return json_pack("{s:s, s:b, s:b, s:s, s:s, s:o}", "kind", j->kind->name, "ran", ran,
                     "ok", ran && !j->set->bad && j->status == MF_OK, "status",
                     mf_strstatus(j->status), "message",
                     j->msg[0] ? j->msg : ran ? j->set->msg : "", "files",
                     files ? files : json_array());
}

json_t *mf_batch_result_json(const mf_batch_result *r)
{
    json_t *jobs = json_array(), *diag = json_array();
    for (size_t i = 0; i < r->njobs; i++)
        json_array_append_new(jobs, job_json(&r->job[i]));
    for (size_t i = 0; i <= r->ndiag; i++) {
        /* the Joule recordings', then the bending recording's */
        const mf_batch_diagnosis *d = i < r->ndiag ? &r->diag[i] : &r->bending_diag;
        if (d->path)
            json_array_append_new(diag, json_pack("{s:s, s:s, s:s}", "path", d->path,
                                                  "verdict", d->r ? d->r->verdict : "",
                                                  "message", d->msg));
    }
    json_t *doc = json_pack("{s:b, s:s, s:o, s:o, s:b, s:s, s:s, s:I, s:b, s:s}", "ok",
                            !r->bad, "params_path", r->params_path, "jobs", jobs,
                            "diagnoses", diag, "actuator_ran", r->actuator_ran,
                            "actuator_note", r->actuator_note, "message", r->msg, "nfiles",
                            (json_int_t)r->nfiles, "report_written", r->report_written,
                            "report_message", r->report_msg);
    /* the lot's place in the archive's history (opts.db) */
    if (doc && r->history)
        json_object_set_new(doc, "history", json_incref(r->history));
    if (doc && r->history_msg[0])
        json_object_set_new(doc, "history_message", json_string(r->history_msg));
    /* whether the batch's tests agree (matfit/consistency.h) */
    if (doc && r->params)
        json_object_set_new(doc, "consistency", mf_consistency_json(r->params, NULL));
    return doc;
}
