/* The lot archive and its control charts (archive/): Nelson's rules on
 * constructed sequences; randomised lot series with a known outlier, step
 * or drift (the rules fire where they should, the change is located) and
 * in control (the alarms no more often than the chart's stated rate); the
 * archive on SQLite: a lot recorded whole and once, listed in test order,
 * removed with its reason, charted, a new lot judged against it, exported;
 * an archive of schema version 1 migrated.  The PostgreSQL path and the
 * many-process and kill -9 cases are tests/archive.sh's. */
#include "harness.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <sqlite3.h>
#include <unistd.h>

#include "matfit/archive.h"
#include "matfit/spc.h"

/* ---- the rules --------------------------------------------------------- */

static unsigned fired_at_end(const double *z, size_t n)
{
    return mf_spc_rules_at(z, n, n - 1, MF_SPC_RULES_ALL);
}

static void test_rules_constructed(void **state)
{
    (void)state;
    double z[20];
    /* 1: beyond 3 sigma */
    for (int i = 0; i < 20; i++)
        z[i] = (i % 2 ? 0.3 : -0.3);
    z[10] = 3.2;
    assert_true(fired_at_end(z, 11) & MF_SPC_RULE1);
    z[10] = 2.9;
    assert_false(fired_at_end(z, 11) & MF_SPC_RULE1);
    /* 2: nine on one side, not eight */
    for (int i = 0; i < 9; i++)
        z[i] = 0.2 + 0.01 * (i % 3);
    assert_true(fired_at_end(z, 9) & MF_SPC_RULE2);
    assert_false(fired_at_end(z, 8) & MF_SPC_RULE2);
    /* 3: six rising, not five */
    for (int i = 0; i < 6; i++)
        z[i] = -1 + 0.3 * i;
    assert_true(fired_at_end(z, 6) & MF_SPC_RULE3);
    z[0] = 5;
    assert_false(fired_at_end(z, 6) & MF_SPC_RULE3);
    /* 4: fourteen alternating */
    for (int i = 0; i < 14; i++)
        z[i] = i % 2 ? 0.5 : -0.5;
    assert_true(fired_at_end(z, 14) & MF_SPC_RULE4);
    assert_false(fired_at_end(z, 13) & MF_SPC_RULE4);
    /* 5: two of three beyond 2 sigma, the last among them */
    double r5[3] = {2.5, 0.1, 2.2};
    assert_true(fired_at_end(r5, 3) & MF_SPC_RULE5);
    r5[2] = -2.2; /* other sides */
    assert_false(fired_at_end(r5, 3) & MF_SPC_RULE5);
    /* 6: four of five beyond 1 sigma */
    double r6[5] = {1.2, 1.5, 0.2, 1.1, 1.3};
    assert_true(fired_at_end(r6, 5) & MF_SPC_RULE6);
    r6[1] = 0.5;
    assert_false(fired_at_end(r6, 5) & MF_SPC_RULE6);
    /* 7: fifteen within 1 sigma */
    double r7[15];
    for (int i = 0; i < 15; i++)
        r7[i] = i % 2 ? 0.4 : -0.3;
    r7[7] = 0.35; /* no alternation of fourteen either way */
    assert_true(fired_at_end(r7, 15) & MF_SPC_RULE7);
    r7[3] = 1.4;
    assert_false(fired_at_end(r7, 15) & MF_SPC_RULE7);
    /* 8: eight beyond 1 sigma on both sides */
    double r8[8] = {1.5, -1.4, -1.2, 1.3, 1.6, -1.1, 1.2, -1.5};
    assert_true(fired_at_end(r8, 8) & MF_SPC_RULE8);
    for (int i = 0; i < 8; i++)
        r8[i] = fabs(r8[i]);
    assert_false(fired_at_end(r8, 8) & MF_SPC_RULE8);
    /* identical values are ties, no side */
    for (int i = 0; i < 12; i++)
        z[i] = 1e-13 * (i % 3);
    assert_int_equal(fired_at_end(z, 12), 0);
}

static void test_rules_parse(void **state)
{
    (void)state;
    unsigned m = 0;
    mf_error err = {0};
    assert_int_equal(mf_spc_rules_parse("all", &m, &err), MF_OK);
    assert_int_equal(m, MF_SPC_RULES_ALL);
    assert_int_equal(mf_spc_rules_parse("we", &m, &err), MF_OK);
    assert_int_equal(m, MF_SPC_RULE1 | MF_SPC_RULE2 | MF_SPC_RULE5 | MF_SPC_RULE6);
    assert_int_equal(mf_spc_rules_parse("1,3,8", &m, &err), MF_OK);
    assert_int_equal(m, MF_SPC_RULE1 | MF_SPC_RULE3 | MF_SPC_RULE8);
    assert_int_equal(mf_spc_rules_parse("1,9", &m, &err), MF_EINVAL);
    assert_non_null(strstr(err.msg, "1 to 8"));
    assert_int_equal(mf_spc_rules_parse("12", &m, &err), MF_EINVAL);
    assert_int_equal(mf_spc_rules_parse("", &m, &err), MF_EINVAL);
}

/* ---- randomised series ---------------------------------------------------- */

/* A process: n lots, centre mu, between-lot tau, own errors s_i drawn
 * from 0.2 to 2 tau (heteroscedastic, as lots measured on different
 * days); x_i = mu + b_i + e_i. */
struct proc {
    size_t n;
    double mu, tau, x[80], se[80];
};

static void draw(gsl_rng *r, struct proc *p, size_t n)
{
    p->n = n;
    p->mu = gsl_ran_flat(r, -100, 100);
    p->tau = pow(10, gsl_ran_flat(r, -3, 2));
    for (size_t i = 0; i < n; i++) {
        p->se[i] = p->tau * gsl_ran_flat(r, 0.2, 2);
        p->x[i] = p->mu + gsl_ran_gaussian(r, p->tau) + gsl_ran_gaussian(r, p->se[i]);
    }
}

/* The total sigma of lot i. */
static double sig(const struct proc *p, size_t i)
{
    return sqrt(p->tau * p->tau + p->se[i] * p->se[i]);
}

static void test_outlier_fires_rule1(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35001);
    int hit = 0, wide = 0, trials = 100;
    for (int t = 0; t < trials; t++) {
        struct proc p;
        draw(r, &p, 20 + gsl_rng_uniform_int(r, 41));
        size_t k = 5 + gsl_rng_uniform_int(r, p.n - 5);
        double size = gsl_ran_flat(r, 6, 10) * (gsl_rng_uniform(r) < 0.5 ? -1 : 1);
        p.x[k] = p.mu + size * sig(&p, k);
        mf_spc *s = mf_spc_alloc(p.n);
        mf_error err = {0};
        assert_int_equal(mf_spc_fit(s, p.x, p.se, NULL, MF_SPC_RULES_ALL | MF_SPC_NO_RATE, &err),
                         MF_OK);
        /* tau is estimated from the series itself: where the lots' own
         * errors are as large as tau it may come out twice too large by
         * chance, and an outlier of 6 true sigmas then shows as 3 */
        hit += (s->fired[k] & MF_SPC_RULE1) && !s->used[k];
        /* the limits are the process's, not widened by the outlier */
        wide += !(s->tau < 2.0 * p.tau + 0.5 * s->within);
        mf_spc_free(s);
    }
    print_message("outliers: %d of %d flagged by rule 1 and set aside; tau too wide in %d\n",
                  hit, trials, wide);
    assert_true(hit >= trials * 90 / 100);
    assert_true(wide <= trials * 5 / 100);
    gsl_rng_free(r);
}

static void test_step_located(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35002);
    int located = 0, near = 0, fired_after = 0, tau_ok = 0, trials = 60;
    for (int t = 0; t < trials; t++) {
        struct proc p;
        draw(r, &p, 24 + gsl_rng_uniform_int(r, 37));
        size_t m = p.n / 3 + gsl_rng_uniform_int(r, p.n / 3);
        double size = gsl_ran_flat(r, 2.5, 4) * (gsl_rng_uniform(r) < 0.5 ? -1 : 1);
        double sd = sqrt(p.tau * p.tau + 1.3 * p.tau * p.tau); /* a typical lot's */
        for (size_t i = m; i < p.n; i++)
            p.x[i] += size * sd;
        mf_spc *s = mf_spc_alloc(p.n);
        assert_int_equal(mf_spc_fit(s, p.x, p.se, NULL, MF_SPC_RULES_ALL | MF_SPC_NO_RATE, NULL),
                         MF_OK);
        if (s->change == MF_SPC_STEP) {
            located++;
            near += (s->step_at + 2 >= m && s->step_at <= m + 2);
            assert_true(fabs(s->step - size * sd) < 4 * s->step_se + 0.1 * fabs(size * sd));
        }
        /* the limits stay the process's: the step does not collapse or
         * widen tau (phase I works from the median) */
        tau_ok += s->tau > 0.3 * p.tau && s->tau < 2.5 * p.tau;
        if (getenv("MATFIT_DEBUG"))
            print_message("tau ratio %.2f n %zu used %zu step %.1f\n", s->tau / p.tau, p.n, s->nused, size);
        unsigned after = 0;
        for (size_t i = m; i < p.n; i++)
            after |= s->fired[i];
        fired_after += after != 0;
        mf_spc_free(s);
    }
    /* a step of 2.5 to 4 sigma over >= 8 lots either side: found nearly
     * always, at its place, and the rules say so after it */
    print_message("steps: %d located, %d within 2 lots, %d alarmed after, tau kept in %d\n",
                  located, near, fired_after, tau_ok);
    assert_true(located >= trials * 9 / 10);
    assert_true(near >= located * 9 / 10);
    /* the rules alone miss some short segments (nine in a row needs
     * nine); the located step is the chart's main answer */
    assert_true(fired_after >= trials * 85 / 100);
    assert_true(tau_ok >= trials * 9 / 10);
    gsl_rng_free(r);
}

static void test_drift_located(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35003);
    int trend = 0, changed = 0, slope_ok = 0, trials = 60;
    for (int t = 0; t < trials; t++) {
        struct proc p;
        draw(r, &p, 25 + gsl_rng_uniform_int(r, 36));
        double total = gsl_ran_flat(r, 5, 8) * (gsl_rng_uniform(r) < 0.5 ? -1 : 1);
        double sd = sqrt(2.3) * p.tau, slope = total * sd / (double)(p.n - 1);
        for (size_t i = 0; i < p.n; i++)
            p.x[i] += slope * (double)i;
        mf_spc *s = mf_spc_alloc(p.n);
        assert_int_equal(mf_spc_fit(s, p.x, p.se, NULL, MF_SPC_RULES_ALL | MF_SPC_NO_RATE, NULL),
                         MF_OK);
        changed += s->change != MF_SPC_STABLE && s->any;
        if (s->change == MF_SPC_TREND) {
            trend++;
            slope_ok += fabs(s->slope - slope) < 3 * s->slope_se;
        }
        mf_spc_free(s);
    }
    /* a drift of 5 to 8 sigma across the series: a change and an alarm
     * nearly always, called a trend (not a step) mostly */
    print_message("drifts: %d changed with an alarm, %d trends, %d slopes within 3 se\n",
                  changed, trend, slope_ok);
    assert_true(changed >= trials * 9 / 10);
    assert_true(trend >= trials * 3 / 4);
    assert_true(slope_ok >= trend * 9 / 10);
    gsl_rng_free(r);
}

/* In control: the share of series that fire some rule is the rate the
 * chart states (its own simulation), and a step or trend is rarely
 * located in a series that has none. */
#ifndef STATED_EVERY
#define STATED_EVERY 80
#endif
static void test_in_control_rate(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35004);
    const char *full = getenv("MATFIT_FULL");
    /* the sanitizers' run checks the same paths on fewer series */
    int trials = full ? 2000 : getenv("MATFIT_SANITIZED") ? 120 : 400;
    for (size_t n = 15; n <= 45; n += 30) {
        int alarms = 0, changes = 0;
        double stated = 0;
        int nstated = 0;
        for (int t = 0; t < trials; t++) {
            struct proc p;
            draw(r, &p, n);
            mf_spc *s = mf_spc_alloc(n);
            unsigned rules = MF_SPC_RULES_ALL | (t % STATED_EVERY ? MF_SPC_NO_RATE : 0);
            assert_int_equal(mf_spc_fit(s, p.x, p.se, NULL, rules, NULL), MF_OK);
            alarms += s->any != 0;
            changes += s->change != MF_SPC_STABLE;
            if (!(rules & MF_SPC_NO_RATE)) {
                stated += s->false_alarm;
                nstated++;
            }
            mf_spc_free(s);
        }
        stated /= nstated;
        print_message("in control, %zu lots: %d of %d series alarmed (stated rate %.3f); %d "
                      "changes located\n", n, alarms, trials, stated, changes);
        double obs = (double)alarms / trials;
        double tol = 4 * sqrt(stated * (1 - stated) / trials) + 0.03;
        if (fabs(obs - stated) > tol)
            print_error("n %zu: observed %.3f, stated %.3f (tolerance %.3f)\n", n, obs, stated,
                        tol);
        assert_true(fabs(obs - stated) <= tol);
        assert_true(stated > 0.01 && stated < 0.6);
        assert_true(changes <= trials / 20);
    }
    gsl_rng_free(r);
}

static void test_spc_refuses(void **state)
{
    (void)state;
    double x[4] = {1, 2, 3, 4}, se[4] = {0.1, 0.1, 0.1, 0.1};
    mf_spc *s = mf_spc_alloc(4);
    mf_error err = {0};
    assert_int_equal(mf_spc_fit(s, x, se, NULL, MF_SPC_RULES_ALL, &err), MF_EINPUT);
    assert_non_null(strstr(err.msg, "need 5"));
    mf_spc_free(s);
    double y[6] = {2, 2, 2, 2, 2, 2};
    s = mf_spc_alloc(6);
    assert_int_equal(mf_spc_fit(s, y, NULL, NULL, MF_SPC_RULES_ALL, &err), MF_EINPUT);
    assert_non_null(strstr(err.msg, "do not vary"));
    mf_spc_free(s);
}

/* ---- the archive on SQLite ---------------------------------------------- */

static char tmpdir[256];

static const char *dbpath(const char *name)
{
    static char p[400];
    snprintf(p, sizeof p, "%s/%s", tmpdir, name);
    return p;
}

/* A lot of given values (its identity is its values): Tg and a linear
 * resistivity over 25 to 55 degC. */
static mf_params *lot(const char *batch, double tg, double rho25)
{
    mf_params *P = mf_params_alloc("CPLA", batch);
    mf_error err = {0};
    assert_int_equal(mf_params_set_scalar(P, "tg_dsc", "glass transition", tg, "degC", 0.05,
                                          "synthetic", NULL, &err), MF_OK);
    mf_function f = {0};
    snprintf(f.form, sizeof f.form, "linear");
    snprintf(f.variable, sizeof f.variable, "temperature_C");
    f.npar = 3;
    const char *nm[3] = {"value", "slope", "ref"}, *un[3] = {"ohm*m", "ohm*m/K", "degC"};
    double v[3] = {rho25, 0.002, 25}, se[3] = {0.002, 2e-5, NAN};
    for (int k = 0; k < 3; k++) {
        snprintf(f.names[k], sizeof f.names[k], "%s", nm[k]);
        snprintf(f.units[k], sizeof f.units[k], "%s", un[k]);
        f.value[k] = v[k];
        f.se[k] = se[k];
    }
    f.cov[0] = 0.002 * 0.002;
    f.cov[4] = 2e-5 * 2e-5;
    f.has_cov = 1;
    f.range[0] = 25;
    f.range[1] = 55;
    assert_int_equal(mf_params_set_function(P, "resistivity", "resistivity", "ohm*m", &f,
                                            "synthetic", NULL, &err), MF_OK);
    return P;
}

static void test_archive_sqlite(void **state)
{
    (void)state;
    mf_archive *A = NULL;
    mf_error err = {0};
    assert_int_equal(mf_archive_open(dbpath("a.db"), MF_ARCHIVE_CREATE, &A, &err), MF_OK);
    assert_string_equal(mf_archive_engine(A), "sqlite");
    assert_int_equal(mf_archive_found_version(A), 0);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35005);
    /* twenty lots, a step of +1.5 degC in Tg from the thirteenth; added
     * out of test order (the dates order them) */
    char ids[20][65];
    for (int k = 0; k < 20; k++) {
        int i = (k * 7) % 20;
        char name[32], date[16];
        snprintf(name, sizeof name, "L%02d", i);
        snprintf(date, sizeof date, "2026-%02d-%02d", 1 + i / 2, 1 + 10 * (i % 2));
        mf_params *P = lot(name, 57 + gsl_ran_gaussian(r, 0.3) + (i >= 12 ? 1.5 : 0),
                           0.50 + gsl_ran_gaussian(r, 0.01));
        mf_archive_lot_info info = {NULL, i % 3 ? "ana" : "ben", date, "test"};
        json_t *doc = NULL;
        assert_int_equal(mf_archive_add(A, P, NULL, &info, &doc, &err), MF_OK);
        assert_true(json_is_true(json_object_get(doc, "added")));
        snprintf(ids[i], 65, "%s", json_string_value(json_object_get(doc, "id")));
        json_decref(doc);
        /* the same lot again: one lot, said */
        assert_int_equal(mf_archive_add(A, P, NULL, &info, &doc, &err), MF_OK);
        assert_false(json_is_true(json_object_get(doc, "added")));
        json_decref(doc);
        mf_params_free(P);
    }
    json_t *list = mf_archive_list(A, &err);
    assert_int_equal(json_array_size(list), 20);
    for (size_t i = 0; i < 20; i++) { /* in test order */
        char name[32];
        snprintf(name, sizeof name, "L%02zu", i);
        assert_string_equal(json_string_value(json_object_get(json_array_get(list, i), "lot")),
                            name);
        assert_int_equal(json_integer_value(json_object_get(json_array_get(list, i),
                                                            "quantities")), 2);
    }
    json_decref(list);
    /* the chart locates the step before L12 */
    json_t *t = mf_archive_trend(A, "tg_dsc", 0, 0, NULL, MF_SPC_RULES_ALL, &err);
    assert_non_null(t);
    json_t *ch = json_object_get(t, "change");
    assert_string_equal(json_string_value(json_object_get(ch, "kind")), "step");
    const char *at = json_string_value(json_object_get(ch, "at_lot"));
    assert_true(strcmp(at, "L11") == 0 || strcmp(at, "L12") == 0 || strcmp(at, "L13") == 0);
    assert_close_abs(json_number_value(json_object_get(ch, "size")), 1.5, 0.6);
    assert_true(json_array_size(json_object_get(t, "out_of_control")) > 0);
    assert_true(json_is_number(json_object_get(t, "false_alarm")));
    json_decref(t);
    /* a function needs its point */
    assert_null(mf_archive_trend(A, "resistivity", 0, 0, NULL, MF_SPC_RULES_ALL, &err));
    assert_non_null(strstr(err.msg, "--at"));
    t = mf_archive_trend(A, "resistivity", 1, 40, NULL, MF_SPC_RULES_ALL, &err);
    assert_non_null(t);
    assert_int_equal(json_integer_value(json_object_get(t, "charted")), 20);
    json_decref(t);
    /* outside every lot's fitted range: listed, not charted */
    assert_null(mf_archive_trend(A, "resistivity", 1, 90, NULL, MF_SPC_RULES_ALL, &err));
    assert_null(mf_archive_trend(A, "no_such", 0, 0, NULL, MF_SPC_RULES_ALL, &err));
    assert_non_null(strstr(err.msg, "no_such"));
    /* removed lots leave the limits, with their reason */
    mf_error e2 = {0};
    assert_int_equal(mf_archive_remove(A, "L03", "", &e2), MF_EINPUT);
    assert_int_equal(mf_archive_remove(A, "L03", "contaminated die", &err), MF_OK);
    assert_int_equal(mf_archive_remove(A, "L03", "again", &e2), MF_EINPUT);
    assert_non_null(strstr(e2.msg, "already removed"));
    assert_int_equal(mf_archive_remove(A, "nope", "x", &e2), MF_EINPUT);
    char pre[9];
    snprintf(pre, sizeof pre, "%.8s", ids[4]);
    json_t *sh = mf_archive_show(A, pre, &err); /* by id prefix */
    assert_non_null(sh);
    assert_string_equal(json_string_value(json_object_get(sh, "lot")), "L04");
    assert_string_equal(json_string_value(json_object_get(sh, "operator")), "ana");
    assert_true(json_is_object(json_object_get(json_object_get(json_object_get(sh, "quantities"),
                                                               "resistivity"), "function")));
    json_decref(sh);
    t = mf_archive_trend(A, "tg_dsc", 0, 0, NULL, MF_SPC_RULES_ALL, &err);
    assert_int_equal(json_integer_value(json_object_get(t, "charted")), 19);
    assert_int_equal(json_array_size(json_object_get(t, "removed")), 1);
    json_decref(t);
    /* a new lot against the history: in control, then 2 degC off */
    mf_params *N = lot("new-ok", 58.6, 0.5);
    json_t *c = mf_archive_check(A, N, "new-ok", MF_SPC_RULES_ALL, &err);
    assert_non_null(c);
    assert_int_equal(json_array_size(json_object_get(c, "rows")), 1 + 5);
    mf_params_free(N);
    json_decref(c);
    N = lot("new-bad", 61.5, 0.5);
    c = mf_archive_check(A, N, "new-bad", MF_SPC_RULES_ALL, &err);
    assert_false(json_is_true(json_object_get(c, "pass")));
    json_t *row0 = json_array_get(json_object_get(c, "rows"), 0);
    assert_string_equal(json_string_value(json_object_get(row0, "quantity")), "tg_dsc");
    assert_string_equal(json_string_value(json_object_get(row0, "result")), "OUT OF CONTROL");
    assert_true(json_number_value(json_object_get(row0, "z")) > 3);
    json_decref(c);
    mf_params_free(N);
    /* export: a scalar row per lot and a row per function parameter */
    json_t *x = mf_archive_export(A, &err);
    assert_int_equal(json_array_size(json_object_get(x, "rows")), 20 * (1 + 3));
    assert_int_equal(json_array_size(json_object_get(x, "columns")), 14);
    json_decref(x);
    gsl_rng_free(r);
    mf_archive_close(A);
    /* reopened: the version is current, nothing migrates */
    assert_int_equal(mf_archive_open(dbpath("a.db"), 0, &A, &err), MF_OK);
    assert_int_equal(mf_archive_found_version(A), MF_ARCHIVE_SCHEMA_VERSION);
    mf_archive_close(A);
}

/* The gate's family of quantities: a good lot fails it about as often as
 * one quantity at 3 sigma would (0.27 %), not once per quantity. */
static void test_gate_family_rate(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 35006);
    enum { NQ = 12, LOTS = 30, HIST = 3 };
    const int NEW = getenv("MATFIT_SANITIZED") ? 40 : 150;
    int fails = 0, judged = 0;
    for (int h = 0; h < HIST; h++) {
        char db[64];
        snprintf(db, sizeof db, "fam%d.db", h);
        mf_archive *A = NULL;
        mf_error err = {0};
        assert_int_equal(mf_archive_open(dbpath(db), MF_ARCHIVE_CREATE, &A, &err), MF_OK);
        double mu[NQ], tau[NQ];
        for (int q = 0; q < NQ; q++) {
            mu[q] = gsl_ran_flat(r, 1, 100);
            tau[q] = mu[q] * pow(10, gsl_ran_flat(r, -3, -1));
        }
        for (int k = 0; k < LOTS + NEW; k++) {
            char name[32];
            snprintf(name, sizeof name, "h%d-%03d", h, k);
            mf_params *P = mf_params_alloc("CPLA", name);
            for (int q = 0; q < NQ; q++) {
                char qn[16];
                snprintf(qn, sizeof qn, "q%02d", q);
                double se = tau[q] * gsl_ran_flat(r, 0.2, 1.5);
                double v = mu[q] + gsl_ran_gaussian(r, tau[q]) + gsl_ran_gaussian(r, se);
                assert_int_equal(mf_params_set_scalar(P, qn, "synthetic", v, "1", se, "synthetic",
                                                      NULL, &err), MF_OK);
            }
            if (k < LOTS) {
                char date[32];
                snprintf(date, sizeof date, "2026-%02d-%02d", 1 + k / 28, 1 + k % 28);
                mf_archive_lot_info info = {NULL, NULL, date, NULL};
                assert_int_equal(mf_archive_add(A, P, NULL, &info, NULL, &err), MF_OK);
            } else {
                json_t *c = mf_archive_check(A, P, name, MF_SPC_RULE1, &err);
                assert_non_null(c);
                assert_int_equal(json_integer_value(json_object_get(c, "quantities")), NQ);
                fails += !json_is_true(json_object_get(c, "pass"));
                judged++;
                if (getenv("MATFIT_DEBUG") && !json_is_true(json_object_get(c, "pass"))) {
                    size_t ri;
                    json_t *row;
                    json_array_foreach(json_object_get(c, "rows"), ri, row)
                        if (json_array_size(json_object_get(row, "rules")))
                            print_message("%s z %.2f tau %.3g (true %.3g) lim %.2f\n",
                                          json_string_value(json_object_get(row, "quantity")),
                                          json_number_value(json_object_get(row, "z")),
                                          json_number_value(json_object_get(row, "tau")),
                                          tau[atoi(json_string_value(json_object_get(row, "quantity")) + 1)],
                                          json_number_value(json_object_get(c, "z_limit")));
                }
                json_decref(c);
            }
            mf_params_free(P);
        }
        mf_archive_close(A);
    }
    print_message("gate: %d of %d good lots failed (%d quantities each)\n", fails, judged, NQ);
    /* 0.27 % of 450 is 1.2 with tau known; a 30-lot history estimates
     * each tau to +-25 %, and one that came out tight by chance fails
     * good lots of the wider true process: 1 to 2 % measured
     * (docs/ARCHIVE.md).  At 3 sigma per quantity it would be 3.2 %
     * with every tau known (1 - 0.9973^12). */
    assert_true(fails <= 4 + judged * 2 / 100);
    gsl_rng_free(r);
}

static void test_archive_bad_input(void **state)
{
    (void)state;
    mf_archive *A = NULL;
    mf_error err = {0};
    assert_int_equal(mf_archive_open(dbpath("b.db"), MF_ARCHIVE_CREATE, &A, &err), MF_OK);
    mf_params *P = lot("x", 57, 0.5);
    static const char *const dates[] = {"2026-13-01", "2026-02-30", "2025-02-29", "2026-1-01",
                                        "2026-01-01x", ""};
    for (size_t k = 0; k < sizeof dates / sizeof *dates; k++) {
        mf_archive_lot_info bad = {NULL, NULL, dates[k], NULL};
        assert_int_equal(mf_archive_add(A, P, NULL, &bad, NULL, &err), MF_EINPUT);
        assert_non_null(strstr(err.msg, "YYYY-MM-DD"));
    }
    /* no archive where none was made: refused, not taken as empty */
    mf_archive *none = NULL;
    assert_int_equal(mf_archive_open(dbpath("none.db"), 0, &none, &err), MF_EINPUT);
    assert_non_null(strstr(err.msg, "no archive"));
    assert_int_not_equal(access(dbpath("none.db"), F_OK), 0);
    json_t *l = mf_archive_list(A, &err);
    assert_int_equal(json_array_size(l), 0); /* nothing written */
    json_decref(l);
    /* too short a history: the chart refuses, the gate leaves it unjudged */
    for (int i = 0; i < 3; i++) {
        char d[32];
        snprintf(d, sizeof d, "2026-01-0%d", i + 1);
        mf_params *Q = lot(d, 57 + 0.1 * i, 0.5);
        mf_archive_lot_info info = {NULL, NULL, d, NULL};
        assert_int_equal(mf_archive_add(A, Q, NULL, &info, NULL, &err), MF_OK);
        mf_params_free(Q);
    }
    assert_null(mf_archive_trend(A, "tg_dsc", 0, 0, NULL, MF_SPC_RULES_ALL, &err));
    assert_non_null(strstr(err.msg, "need 5"));
    json_t *c = mf_archive_check(A, P, "x", MF_SPC_RULES_ALL, &err);
    assert_false(json_is_true(json_object_get(c, "pass")));
    assert_int_equal(json_array_size(json_object_get(c, "rows")), 0);
    assert_true(json_array_size(json_object_get(c, "unjudged")) > 0);
    json_decref(c);
    mf_params_free(P);
    mf_archive_close(A);
    /* not a database; a newer schema */
    FILE *f = fopen(dbpath("junk.db"), "w");
    fputs("this is not a database, it is long enough to be read as a header......\n", f);
    fclose(f);
    assert_int_not_equal(mf_archive_open(dbpath("junk.db"), 0, &A, &err), MF_OK);
    assert_non_null(strstr(err.msg, "junk.db"));
    sqlite3 *h;
    assert_int_equal(sqlite3_open(dbpath("new.db"), &h), SQLITE_OK);
    assert_int_equal(sqlite3_exec(h, "CREATE TABLE mf_meta (key TEXT PRIMARY KEY, value TEXT);"
                                     "INSERT INTO mf_meta VALUES ('schema_version', '99');",
                                  NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(h);
    assert_int_equal(mf_archive_open(dbpath("new.db"), 0, &A, &err), MF_EINPUT);
    assert_non_null(strstr(err.msg, "newer"));
}

/* An archive of schema version 1 (tests/data/archive_v1.sql) opened by
 * this build: migrated to the current version, its lots whole, the
 * warnings their files carry back-filled, usable for new lots. */
static void test_archive_migrates_v1(void **state)
{
    (void)state;
    FILE *f = fopen("tests/data/archive_v1.sql", "r");
    assert_non_null(f);
    char sql[16384];
    size_t n = fread(sql, 1, sizeof sql - 1, f);
    fclose(f);
    sql[n] = '\0';
    sqlite3 *h;
    assert_int_equal(sqlite3_open(dbpath("v1.db"), &h), SQLITE_OK);
    assert_int_equal(sqlite3_exec(h, sql, NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(h);
    mf_archive *A = NULL;
    mf_error err = {0};
    assert_int_equal(mf_archive_open(dbpath("v1.db"), 0, &A, &err), MF_OK);
    assert_int_equal(mf_archive_found_version(A), 1);
    json_t *l = mf_archive_list(A, &err);
    assert_int_equal(json_array_size(l), 2);
    json_t *b = json_array_get(l, 1);
    assert_string_equal(json_string_value(json_object_get(b, "lot")), "old-b");
    assert_string_equal(json_string_value(json_object_get(b, "status")), "accepted");
    assert_int_equal(json_integer_value(json_object_get(b, "warnings")), 1);
    json_decref(l);
    mf_params *P = lot("after", 57, 0.5);
    assert_int_equal(mf_archive_add(A, P, NULL, NULL, NULL, &err), MF_OK);
    assert_int_equal(mf_archive_remove(A, "old-a", "pre-2026 method", &err), MF_OK);
    mf_params_free(P);
    mf_archive_close(A);
    assert_int_equal(mf_archive_open(dbpath("v1.db"), 0, &A, &err), MF_OK);
    assert_int_equal(mf_archive_found_version(A), MF_ARCHIVE_SCHEMA_VERSION);
    mf_archive_close(A);
}

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mf_archive_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", getenv("MATFIT_KEEP") ? "/nonexistent" : tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rules_constructed),  cmocka_unit_test(test_rules_parse),
        cmocka_unit_test(test_outlier_fires_rule1), cmocka_unit_test(test_step_located),
        cmocka_unit_test(test_drift_located),      cmocka_unit_test(test_in_control_rate),
        cmocka_unit_test(test_spc_refuses),        cmocka_unit_test(test_archive_sqlite),
        cmocka_unit_test(test_gate_family_rate),   cmocka_unit_test(test_archive_bad_input),
        cmocka_unit_test(test_archive_migrates_v1),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
