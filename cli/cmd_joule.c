/* matfit joule FILE...: C and H of Joule heating and cooling (Eq. 2). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"
#include "matfit/stats.h"

const char cmd_joule_usage[] =
    "Usage: matfit joule [OPTIONS] FILE...\n"
    "Fit the lumped thermal model of the paper's Equation (2),\n"
    "C*dT/dt = P(t) - H*(T - Ta), to Joule heating and cooling recordings\n"
    "(test = joule): C and H (and the ambient Ta, starting from the recorded\n"
    "one), with c = C/m in J/(kg*K) and h = H/A in W/(m^2*K). P = I*V when the\n"
    "voltage across the sample is recorded, I^2*R(T) from the resistivity of\n"
    "--params otherwise. Reports the steady state for the recorded drive, the\n"
    "time to reach Tg, the passive cooling time from Tg to within 1 K of\n"
    "ambient and the runaway current. Several recordings are combined by\n"
    "their inverse-variance weighted mean.\n"
    "\n"
    "  --params FILE         parameter file with 'resistivity' (and 'tg_dsc')\n"
    "  --tg T                Tg in degC (default: tg_dsc of --params, else 55)\n"
    "  --fix-ambient         keep Ta at the recorded ambient_C\n"
    "  --starts N            multistart starts (default 3)\n"
    "  --write-params FILE   add heat_capacity, loss_coefficient,\n"
    "                        specific_heat and h to the parameter file FILE\n"
    CLI_FIT_USAGE_TAIL;

struct joule_cli {
    mf_joule_options o;
    const char *params_path;
    mf_params *P;
};

static void *jfit(mf_dataset *ds, void *opts, mf_error *err)
{
    struct joule_cli *jc = opts;
    if (jc->params_path && !jc->P) {
        if (mf_params_read(jc->params_path, &jc->P, err) != MF_OK)
            return NULL;
        jc->o.params = jc->P;
    }
    mf_joule_result *r = NULL;
    return mf_joule_fit(ds, &jc->o, &r, err) == MF_OK ? r : NULL;
}
static void jfree(void *r) { mf_joule_result_free(r); }
static int jstatus(const void *res, char *why, size_t n)
{
    const mf_joule_result *r = res;
    snprintf(why, n, "%s", r->reason);
    return r->status;
}
static void jreport(FILE *fp, const void *r) { mf_report_joule(fp, r); }

/* Weighted means over the recordings of C, H, c, h (in that order). */
static void combine(void *const *res, size_t n, double m[4], double se[4])
{
    double *x = malloc(n * sizeof *x), *s = malloc(n * sizeof *s);
    for (int q = 0; x && s && q < 4; q++) {
        for (size_t i = 0; i < n; i++) {
            const mf_joule_result *r = res[i];
            const double v[4] = {r->C, r->H, r->c, r->h};
            const double e[4] = {r->se_C, r->se_H, r->se_c, r->se_h};
            x[i] = v[q];
            s[i] = e[q];
        }
        mf_weighted_mean(x, s, n, &m[q], &se[q]);
    }
    free(x);
    free(s);
}

static json_t *jjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = n == 1 ? mf_report_joule_json(res[0]) : json_object();
    json_t *files = json_array();
    for (size_t i = 0; i < n; i++) {
        json_t *f = mf_report_joule_json(res[i]);
        json_object_set_new(f, "file", json_string(mf_dataset_path(ds[i])));
        json_array_append_new(files, f);
    }
    if (n > 1) {
        double m[4], se[4];
        combine(res, n, m, se);
        const char *k[4] = {"heat_capacity_J_per_K", "loss_W_per_K",
                            "specific_heat_J_per_kgK", "h_W_per_m2K"};
        const char *ks[4] = {"heat_capacity_stderr", "loss_stderr",
                             "specific_heat_stderr", "h_stderr"};
        for (int q = 0; q < 4; q++) {
            json_object_set_new(doc, k[q], mf_json_num(m[q]));
            json_object_set_new(doc, ks[q], mf_json_num(se[q]));
        }
        json_object_set_new(doc, "combined", json_string("weighted mean"));
    }
    json_object_set_new(doc, "files", files);
    return doc;
}

static int jparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    (void)ds;
    double m[4], se[4];
    combine(res, n, m, se);
    const char *meth = "least squares of the lumped model (paper, Eq. 2) to "
                       "the recorded temperature";
    int rc;
    if ((rc = mf_params_set_scalar(P, "heat_capacity",
                                   "lumped heat capacity C = m*c of the Joule "
                                   "sample",
                                   m[0], "J/K", se[0], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "loss_coefficient",
                                   "lumped loss H = h*A of the Joule sample",
                                   m[1], "W/K", se[1], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "specific_heat",
                                   "specific heat c = C/m", m[2], "J/(kg*K)",
                                   se[2], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "h",
                                   "heat-transfer coefficient h = H/A "
                                   "(whole surface)",
                                   m[3], "W/(m^2*K)", se[3], meth, prov, err)))
        return rc;
    /* The density the fit used, where the recording gave it. */
    double dens;
    if (mf_dataset_meta_number_or(ds[0], "density_kg_m3", NAN, &dens, NULL) ==
            MF_OK &&
        isfinite(dens) && !mf_params_has(P, "density"))
        rc = mf_params_set_scalar(P, "density", "density (as recorded)", dens,
                                  "kg/m^3", NAN, "given in the recording",
                                  prov, err);
    return rc;
}

static int jopt(int opt, const char *arg, void *ctx)
{
    struct joule_cli *jc = ctx;
    double v;
    switch (opt) {
    case 'P': jc->params_path = arg; return CLI_OK;
    case 'g': return cli_number("joule", "--tg", arg, &jc->o.tg_C);
    case 'f': jc->o.fix_ambient = 1; return CLI_OK;
    case 's':
        if (cli_number("joule", "--starts", arg, &v) || v < 1 || v > 1000)
            return cli_usage("joule", "--starts takes 1 to 1000");
        jc->o.n_starts = (int)v;
        return CLI_OK;
    default: return CLI_USAGE;
    }
}

int cmd_joule(int argc, char **argv)
{
    static const struct fit_kind kind = {"joule", "joule", jfit, jfree,
                                         jstatus, jreport, jjson, jparams, NULL, NULL};
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"tg", required_argument, NULL, 'g'},
        {"fix-ambient", no_argument, NULL, 'f'},
        {"starts", required_argument, NULL, 's'},
        {0, 0, 0, 0}};
    struct joule_cli jc = {.params_path = NULL, .P = NULL};
    mf_joule_options_default(&jc.o);
    int rc = cli_run_fits(&kind, argc, argv, extra, jopt, &jc);
    mf_params_free(jc.P);
    return rc;
}
