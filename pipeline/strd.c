/* The StRD self-check as a verdict (include/matfit/selfcheck.h): each
 * certified start fitted and judged in significant digits. */
#include "matfit/selfcheck.h"

#include "matfit/dataset.h"
#include "matfit/report.h"
#include "matfit/strd.h"

int mf_strd_check(const char *path, int start, double min_digits, json_t **out, int *all_ok,
                  mf_error *err)
{
    *out = NULL;
    *all_ok = 1;
    mf_dataset *ds = NULL;
    mf_strd pb;
    int rc = mf_dataset_read(path, MF_READ_ANY_KIND, &ds, err);
    if (rc != MF_OK)
        return rc;
    if ((rc = mf_strd_load(ds, &pb, err)) != MF_OK) {
        mf_dataset_free(ds);
        return mf_error_at_code(err, path, rc);
    }
    json_t *all = json_array();
    rc = all ? MF_OK : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    for (int s = 1; s <= 2 && rc == MF_OK; s++) {
        if (start && s != start)
            continue;
        mf_lsq_result *res = mf_lsq_result_alloc(pb.n, pb.np);
        if (!res) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
            break;
        }
        mf_error ferr = {0};
        int frc = mf_strd_fit(&pb, s, NULL, res, &ferr);
        double minv = 11, mins = 11;
        for (size_t j = 0; j < pb.np && frc == MF_OK; j++) {
            double lv = mf_lre(res->value[j], pb.certified[j]);
            double ls = mf_lre(res->se[j], pb.certified_sd[j]);
            minv = lv < minv ? lv : minv;
            mins = ls < mins ? ls : mins;
        }
        int ok = frc == MF_OK && minv >= min_digits;
        *all_ok &= ok;
        json_t *fit = mf_lsq_ran(frc) ? mf_report_lsq_json(res) : json_null();
        json_array_append_new(
            all, json_pack("{s:s, s:s, s:i, s:b, s:b, s:f, s:f, s:f, s:i, s:s, s:o}", "problem",
                           pb.name, "difficulty", pb.difficulty, "start", s, "converged",
                           frc == MF_OK, "ok", ok, "lre_parameters", minv, "lre_stderr", mins,
                           "lre_rss", mf_lre(res->chi2, pb.certified_rss), "nfev", res->nfev,
                           "reason", frc == MF_OK ? "" : res->reason[0] ? res->reason : ferr.msg,
                           "fit", fit));
        mf_lsq_result_free(res);
    }
    mf_strd_release(&pb);
    mf_dataset_free(ds);
    if (rc != MF_OK) {
        json_decref(all);
        return rc;
    }
    *out = all;
    return MF_OK;
}
