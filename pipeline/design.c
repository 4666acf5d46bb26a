/* The actuator designed to targets (include/matfit/design.h): the model of
 * matfit/predict.h searched over the varied dimensions by NLopt, DIRECT-L
 * over the whole box with the constraints as a penalty, then COBYLA from
 * its best point with the constraints held exactly (Powell 1994); the
 * result with each target's 95 % interval, what is active, and how the
 * targets move with each dimension. */
#include "matfit/design.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/actuator.h"
#include "matfit/calibrate.h"
#include "matfit/predict.h"

enum { M_HEAT, M_BEND, M_LOCK };

static const struct {
    const char *key;
    int model;
} outputs[] = {
    {"steady_current_A", M_HEAT}, {"steady_C", M_HEAT},      {"steady_power_W", M_HEAT},
    {"time_to_tg_s", M_HEAT},     {"cooling_time_s", M_HEAT}, {"steady_resistance_ohm", M_HEAT},
    {"joint_deg", M_BEND},        {"tip_angle_deg", M_BEND},  {"max_payload_g", M_LOCK},
    {"time_to_lock_s", M_LOCK}};
#define NOUT (sizeof outputs / sizeof outputs[0])

/* The geometry keys a design varies (hinge positions apart). */
static const char *const geom_vars[] = {"hinge_width_mm", "hinge_length_mm",
                                        "hinge_thickness_mm", "sheet_thickness_mm",
                                        "sheet_width_mm", "encap_above_mm", "encap_below_mm"};
#define NGEOM (sizeof geom_vars / sizeof geom_vars[0])

struct term {
    int out;      /* index in outputs */
    double value; /* the target, or the limit's bound */
    int le;       /* a limit: 1 for <=, 0 for >= */
};
struct var {
    char name[32];
    double lo, hi;
};
struct mf_design_spec {
    size_t nt, nv, nl;
    struct term t[MF_DESIGN_MAX], l[MF_DESIGN_MAX];
    struct var v[MF_DESIGN_MAX];
    double pressure_psi, drive;
    int current; /* the drive is a current (A), not a voltage */
    char active[MF_HINGES_MAX + 2];
};

mf_design_spec *mf_design_spec_alloc(void)
{
    mf_design_spec *s = calloc(1, sizeof *s);
    if (s) {
        s->pressure_psi = 24;
        s->drive = 12;
        snprintf(s->active, sizeof s->active, "123");
    }
    return s;
}

void mf_design_spec_free(mf_design_spec *s)
{
    free(s);
}

static int out_index(const char *key)
{
    for (size_t k = 0; k < NOUT; k++)
        if (strcmp(outputs[k].key, key) == 0)
            return (int)k;
    return -1;
}

/* A variable's name as the design knows it (hinge1_pos_mm .. hinge9_pos_mm
 * for the hinges' centres). */
static int var_known(const char *n)
{
    for (size_t k = 0; k < NGEOM; k++)
        if (strcmp(geom_vars[k], n) == 0)
            return 1;
    int h;
    char tail[16];
    if (sscanf(n, "hinge%d_%15s", &h, tail) == 2 && h >= 1 && h <= MF_HINGES_MAX &&
        strcmp(tail, "pos_mm") == 0)
        return 1;
    return strcmp(n, "voltage") == 0 || strcmp(n, "current") == 0 ||
           strcmp(n, "pressure_psi") == 0;
}

static int number(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && !*end && isfinite(*v);
}

/* Inputs:  s the specification; kind and text as mf_design_spec_add says.
 * Returns: MF_OK, or MF_EINVAL naming the text (s unchanged). */
int mf_design_spec_add(mf_design_spec *s, const char *kind, const char *text, mf_error *err)
{
    char key[64];
    const char *eq = strchr(text, '=');
    if (strcmp(kind, "pressure") == 0 || strcmp(kind, "voltage") == 0 ||
        strcmp(kind, "current") == 0) {
        double v;
        if (!number(text, &v) || !(v > 0))
            return mf_fail(err, MF_EINVAL, "design --%s '%s': expected a positive number",
                           kind, text);
        int varied = 0; /* a varied drive stays the drive the models take */
        for (size_t k = 0; k < s->nv; k++)
            varied |= strcmp(s->v[k].name, "voltage") == 0 || strcmp(s->v[k].name, "current") == 0;
        if (strcmp(kind, "pressure") == 0)
            s->pressure_psi = v;
        else if (!varied)
            s->drive = v, s->current = strcmp(kind, "current") == 0;
        return MF_OK;
    }
    if (strcmp(kind, "active") == 0) {
        unsigned mask;
        if (mf_hinge_set_parse(text, strlen(text), &mask) != MF_OK || !mask)
            return mf_fail(err, MF_EINVAL, "design --active '%s': expected a hinge set of "
                                           "digits (123)", text);
        snprintf(s->active, sizeof s->active, "%s", text);
        return MF_OK;
    }
    if (strcmp(kind, "vary") == 0) {
        const char *colon = eq ? strchr(eq, ':') : NULL;
        double lo, hi;
        char a[64], b[64];
        if (!eq || !colon || eq - text >= (long)sizeof key)
            return mf_fail(err, MF_EINVAL, "design --vary '%s': expected NAME=LO:HI", text);
        snprintf(key, sizeof key, "%.*s", (int)(eq - text), text);
        snprintf(a, sizeof a, "%.*s", (int)(colon - eq - 1), eq + 1);
        snprintf(b, sizeof b, "%s", colon + 1);
        if (!var_known(key))
            return mf_fail(err, MF_EINVAL, "design --vary '%s': '%s' is not one of: %s", text,
                           key, MF_DESIGN_VARIABLES);
        if (!number(a, &lo) || !number(b, &hi) || !(lo < hi))
            return mf_fail(err, MF_EINVAL, "design --vary '%s': expected LO < HI, numbers",
                           text);
        for (size_t k = 0; k < s->nv; k++)
            if (strcmp(s->v[k].name, key) == 0)
                return mf_fail(err, MF_EINVAL, "design --vary '%s': %s is varied already",
                               text, key);
        if (s->nv == MF_DESIGN_MAX)
            return mf_fail(err, MF_EINVAL, "design --vary '%s': at most %d varied", text,
                           MF_DESIGN_MAX);
        if ((strcmp(key, "voltage") == 0 || strcmp(key, "current") == 0) && !(lo > 0))
            return mf_fail(err, MF_EINVAL, "design --vary '%s': a drive above 0", text);
        struct var *v = &s->v[s->nv++];
        snprintf(v->name, sizeof v->name, "%s", key);
        v->lo = lo, v->hi = hi;
        /* a varied drive is the drive the models take */
        if (strcmp(key, "voltage") == 0 || strcmp(key, "current") == 0)
            s->current = strcmp(key, "current") == 0;
        return MF_OK;
    }
    int target = strcmp(kind, "target") == 0, limit = strcmp(kind, "limit") == 0;
    if (!target && !limit)
        return mf_fail(err, MF_EINVAL, "design: unknown kind '%s'", kind);
    const char *op = limit ? strpbrk(text, "<>") : eq;
    int le = op && *op == '<';
    if (!op || (limit && op[1] != '=') || op - text >= (long)sizeof key)
        return mf_fail(err, MF_EINVAL, "design --%s '%s': expected %s", kind, text,
                       limit ? "KEY<=VALUE or KEY>=VALUE" : "KEY=VALUE");
    snprintf(key, sizeof key, "%.*s", (int)(op - text), text);
    double v;
    int o = out_index(key);
    if (o < 0)
        return mf_fail(err, MF_EINVAL, "design --%s '%s': '%s' is not one of: %s", kind, text,
                       key, MF_DESIGN_OUTPUTS);
    if (!number(op + (limit ? 2 : 1), &v))
        return mf_fail(err, MF_EINVAL, "design --%s '%s': expected a number after the %s",
                       kind, text, limit ? "comparison" : "'='");
    size_t *n = target ? &s->nt : &s->nl;
    if (*n == MF_DESIGN_MAX)
        return mf_fail(err, MF_EINVAL, "design --%s '%s': at most %d", kind, text,
                       MF_DESIGN_MAX);
    struct term *t = target ? &s->t[(*n)++] : &s->l[(*n)++];
    t->out = o, t->value = v, t->le = le;
    return MF_OK;
}

/* ---- evaluating a design ------------------------------------------- */

struct ctx {
    const mf_params *P;
    const mf_design_spec *s;
    json_t *base;      /* the geometry file's object ({} for the paper's) */
    int need[3];       /* the models the outputs need */
    size_t nevals;
    double lastx[MF_DESIGN_MAX];
    int have;          /* lastx holds the last point evaluated */
    double out[NOUT];  /* its outputs (NAN: not computed or undefined) */
    double tlim;       /* the hinge's limit there: melting onset, silicone */
    int ok;            /* the point is a design (geometry valid, no runaway) */
    char why[300];     /* else why not */
    mf_actuator a;     /* its actuator */
    mf_materials m;
};

/* The geometry of x as a JSON object (the base with the varied keys). */
static json_t *geometry_of(const struct ctx *c, const double *x)
{
    json_t *g = json_deep_copy(c->base);
    mf_actuator d;
    mf_actuator_default(&d);
    json_t *pos = json_object_get(g, "hinge_pos_mm");
    if (!json_is_array(pos)) { /* the default centres, to set some of them */
        pos = json_array();
        for (int k = 0; k < d.nhinges; k++)
            json_array_append_new(pos, json_real(d.hinge_pos_mm[k]));
        json_object_set_new(g, "hinge_pos_mm", pos);
    }
    for (size_t k = 0; k < c->s->nv; k++) {
        const char *n = c->s->v[k].name;
        int h;
        if (sscanf(n, "hinge%d_", &h) == 1 && strstr(n, "_pos_mm")) {
            while ((int)json_array_size(pos) < h)
                json_array_append_new(pos, json_real(x[k]));
            json_array_set_new(pos, (size_t)h - 1, json_real(x[k]));
        } else if (strcmp(n, "voltage") && strcmp(n, "current") && strcmp(n, "pressure_psi")) {
            json_object_set_new(g, n, json_real(x[k]));
        }
    }
    return g;
}

/* The number of x's drive or pressure, else the specification's. */
static double setting(const struct ctx *c, const double *x, const char *name, double dflt)
{
    for (size_t k = 0; k < c->s->nv; k++)
        if (strcmp(c->s->v[k].name, name) == 0)
            return x[k];
    return dflt;
}

/* One prediction on c's actuator and materials as document. */
static json_t *predict(struct ctx *c, const char *what, const double *x, int intervals)
{
    mf_error e = {0};
    mf_predict_options o;
    if (mf_predict_options_init(&o, what, &e) != MF_OK)
        return NULL;
    char v[40];
    const mf_design_spec *s = c->s;
    const char *drive = s->current ? "current" : "voltage";
    snprintf(v, sizeof v, "%.17g", setting(c, x, drive, s->drive));
    int rc = mf_predict_set(&o, drive, v, &e);
    if (rc == MF_OK && strcmp(what, "heating")) {
        snprintf(v, sizeof v, "%.17g", setting(c, x, "pressure_psi", s->pressure_psi));
        rc = mf_predict_set(&o, "pressure", v, &e);
        if (rc == MF_OK)
            rc = mf_predict_set(&o, "active", s->active, &e);
    }
    if (rc == MF_OK)
        rc = mf_predict_set(&o, "uncertainty", intervals ? "linear" : "none", &e);
    json_t *doc = NULL;
    if (rc == MF_OK && mf_predict_json(&c->m, &c->a, &o, NULL, &doc, &e) == MF_OK && intervals &&
        mf_predict_intervals(c->P, &c->m, &c->a, &o, doc, &e) != MF_OK) {
        json_decref(doc);
        doc = NULL;
    }
    if (!doc)
        snprintf(c->why, sizeof c->why, "%s", e.msg);
    mf_predict_options_clear(&o);
    return doc;
}

static double num(const json_t *o, const char *k)
{
    const json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* Inputs:  c; x the point in the varied names' units; docs (may be NULL)
 *          receives the three models' documents with intervals.
 * Returns: nothing; c->out, c->ok, c->why, c->tlim for x (cached: a
 *          point asked again is not evaluated again). */
static void evaluate(struct ctx *c, const double *x, json_t **docs)
{
    size_t n = c->s->nv;
    if (!docs && c->have && memcmp(x, c->lastx, n * sizeof *x) == 0)
        return;
    memcpy(c->lastx, x, n * sizeof *x);
    c->have = 1;
    c->nevals++;
    for (size_t k = 0; k < NOUT; k++)
        c->out[k] = NAN;
    c->ok = 0;
    c->why[0] = '\0';
    json_t *g = geometry_of(c, x);
    char *text = g ? json_dumps(g, JSON_COMPACT) : NULL;
    json_decref(g);
    mf_error e = {0};
    mf_actuator_default(&c->a);
    int rc = text ? mf_actuator_parse("design", text, strlen(text), &c->a, &e) : MF_ENOMEM;
    free(text);
    if (rc == MF_OK) {
        char applied[512];
        mf_actuator_from_params(c->P, &c->a, applied, sizeof applied);
        rc = mf_materials_from_params(c->P, &c->a, &c->m, &e);
    }
    if (rc != MF_OK) {
        snprintf(c->why, sizeof c->why, "%s", e.msg);
        return;
    }
    c->tlim = fmin(c->m.melt_C, c->m.silicone_max_C);
    static const char *const what[3] = {"heating", "bending", "lock"};
    for (int md = 0; md < 3; md++) {
        if (!c->need[md] && !(docs && md == M_HEAT))
            continue;
        json_t *d = predict(c, what[md], x, docs != NULL);
        if (!d)
            return;
        if (md == M_HEAT)
            for (size_t k = 0; k < 6; k++)
                c->out[k] = num(d, outputs[k].key);
        else if (md == M_BEND) {
            const json_t *row = json_array_get(json_object_get(d, "rows"), 0);
            unsigned mask = 0;
            mf_hinge_set_parse(c->s->active, strlen(c->s->active), &mask);
            int first = 0;
            while (first < MF_HINGES_MAX - 1 && !(mask & (1u << first)))
                first++;
            c->out[6] = json_number_value(json_array_get(json_object_get(row, "joint_deg"),
                                                         (size_t)first));
            c->out[7] = num(row, "tip_angle_deg");
        } else {
            c->out[8] = num(d, "max_payload_g");
            c->out[9] = num(d, "time_to_lock_s");
        }
        if (docs)
            docs[md] = d;
        else
            json_decref(d);
    }
    /* a runaway: no steady state below the limit */
    if (!isfinite(c->out[1])) {
        snprintf(c->why, sizeof c->why, "the hinge runs away (no steady temperature)");
        return;
    }
    c->ok = 1;
}

/* The varied values of the unit point u. */
static void real_x(const mf_design_spec *s, const double *u, double *x)
{
    for (size_t k = 0; k < s->nv; k++)
        x[k] = s->v[k].lo + u[k] * (s->v[k].hi - s->v[k].lo);
}

/* The targets' misfit: the sum of squared relative deviations. */
static double misfit(const struct ctx *c)
{
    double f = 0;
    for (size_t k = 0; k < c->s->nt; k++) {
        const struct term *t = &c->s->t[k];
        double y = c->out[t->out], sc = fmax(fabs(t->value), 1e-12);
        f += isfinite(y) ? (y - t->value) * (y - t->value) / (sc * sc) : 1e6;
    }
    return f;
}

/* Constraint k (<= 0 held): the limits, then the hinge's temperature
 * limit, each relative to its bound. */
static double constraint(const struct ctx *c, size_t k)
{
    if (!c->ok)
        return 1;
    if (k < c->s->nl) {
        const struct term *l = &c->s->l[k];
        double y = c->out[l->out], sc = fmax(fabs(l->value), 1e-12);
        if (!isfinite(y))
            return 1;
        return (l->le ? y - l->value : l->value - y) / sc;
    }
    return (c->out[1] - c->tlim) / fmax(fabs(c->tlim), 1);
}

struct nl {
    struct ctx *c;
    size_t k;
    int penalty; /* the global stage: the constraints in the objective */
};

/* p's context evaluated at the unit point u. */
static struct ctx *at(const struct nl *p, const double *u)
{
    double x[MF_DESIGN_MAX];
    real_x(p->c->s, u, x);
    evaluate(p->c, x, NULL);
    return p->c;
}

static double f_obj(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    struct nl *p = data;
    at(p, u);
    if (!p->c->ok)
        return 1e6;
    double f = misfit(p->c);
    if (p->penalty)
        for (size_t k = 0; k <= p->c->s->nl; k++) {
            double g = constraint(p->c, k);
            f += g > 0 ? 1e3 * (g + g * g) : 0;
        }
    return f;
}

static double f_con(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    const struct nl *p = data;
    return constraint(at(p, u), p->k);
}

/* ---- the result ------------------------------------------------------ */

/* An output's 95 % interval from the models' documents (NULL: none). */
static json_t *ci_of(json_t *const *docs, int o, const char *active)
{
    const json_t *v = NULL;
    if (outputs[o].model == M_HEAT && docs[M_HEAT]) {
        char k[64];
        snprintf(k, sizeof k, "%s_ci95", outputs[o].key);
        v = json_object_get(docs[M_HEAT], k);
    } else if (outputs[o].model == M_BEND && docs[M_BEND]) {
        const json_t *row = json_array_get(json_object_get(docs[M_BEND], "rows"), 0);
        if (o == 7) {
            v = json_object_get(row, "tip_angle_deg_ci95");
        } else {
            unsigned mask = 0;
            mf_hinge_set_parse(active, strlen(active), &mask);
            size_t first = 0;
            while (first < MF_HINGES_MAX - 1 && !(mask & (1u << first)))
                first++;
            v = json_array_get(json_object_get(row, "joint_deg_ci95"), first);
        }
    } else if (outputs[o].model == M_LOCK && docs[M_LOCK]) {
        char k[64];
        snprintf(k, sizeof k, "%s_ci95", outputs[o].key);
        v = json_object_get(docs[M_LOCK], k);
    }
    return json_is_array(v) && json_array_size(v) == 2 ? json_deep_copy(v) : json_null();
}

/* Inputs:  c at the optimum x (evaluated with docs); the unit point u.
 * Returns: the document of mf_design_run. */
static json_t *result(struct ctx *c, const double *x, const double *u, json_t *const *docs)
{
    const mf_design_spec *s = c->s;
    json_t *design = json_object(), *targets = json_array(), *limits = json_array(),
           *active = json_array(), *sens = json_object();
    for (size_t k = 0; k < s->nv; k++)
        json_object_set_new(design, s->v[k].name, json_real(x[k]));
    int feasible = c->ok;
    char msg[2000] = "";
    size_t used = 0;
    for (size_t k = 0; k < s->nt; k++) {
        const struct term *t = &s->t[k];
        double y = c->out[t->out];
        json_t *ci = ci_of(docs, t->out, s->active);
        double lo = json_number_value(json_array_get(ci, 0)),
               hi = json_number_value(json_array_get(ci, 1));
        double dev = (y - t->value) / fmax(fabs(t->value), 1e-12);
        int met = isfinite(y) && ((json_is_array(ci) && t->value >= lo && t->value <= hi) ||
                                  fabs(dev) <= 0.005);
        feasible &= met;
        json_array_append_new(targets, json_pack("{s:s, s:f, s:o, s:o, s:b, s:o}", "key",
                                                 outputs[t->out].key, "target", t->value,
                                                 "value", isfinite(y) ? json_real(y) : json_null(),
                                                 "ci95", ci, "met", met, "deviation",
                                                 isfinite(dev) ? json_real(dev) : json_null()));
        if (!met)
            used += (size_t)snprintf(msg + used, sizeof msg - used,
                                     "%s%s reaches %.4g against %.4g (%+.1f %%)",
                                     used ? "; " : "", outputs[t->out].key, y, t->value,
                                     100 * dev);
    }
    /* what the design presses against */
    for (size_t k = 0; k < s->nv; k++) {
        const char *side = u[k] < 1e-4 ? "lower" : u[k] > 1 - 1e-4 ? "upper" : NULL;
        if (side)
            json_array_append_new(active,
                                  json_pack("{s:s, s:s, s:f}", "what", s->v[k].name, "bound",
                                            side, "value", x[k]));
    }
    for (size_t k = 0; k < s->nl; k++) {
        const struct term *l = &s->l[k];
        double g = constraint(c, k);
        int act = g > -1e-3;
        feasible &= g <= 1e-6;
        json_array_append_new(limits, json_pack("{s:s, s:s, s:f, s:o, s:b}", "key",
                                                outputs[l->out].key, "op", l->le ? "<=" : ">=",
                                                "bound", l->value, "value",
                                                isfinite(c->out[l->out])
                                                    ? json_real(c->out[l->out])
                                                    : json_null(),
                                                "active", act));
        if (act)
            json_array_append_new(active, json_pack("{s:s, s:s, s:f}", "what",
                                                    outputs[l->out].key, "bound",
                                                    l->le ? "limit <=" : "limit >=", "value",
                                                    l->value));
    }
    double gt = constraint(c, s->nl);
    feasible &= gt <= 1e-6;
    if (gt > -0.01)
        json_array_append_new(active, json_pack("{s:s, s:s, s:f}", "what", "steady_C", "bound",
                                                c->m.melt_C <= c->m.silicone_max_C
                                                    ? "the CPLA's melting onset"
                                                    : "the silicone's service limit",
                                                "value", c->tlim));
    /* how the targets move with each dimension at the design: the
     * elasticity (dy/y)/(dx/x) by central differences inside the box */
    double base[NOUT];
    memcpy(base, c->out, sizeof base);
    for (size_t k = 0; k < s->nv; k++) {
        double h = 1e-3 * (s->v[k].hi - s->v[k].lo), xp[MF_DESIGN_MAX], xm[MF_DESIGN_MAX];
        memcpy(xp, x, s->nv * sizeof *x);
        memcpy(xm, x, s->nv * sizeof *x);
        xp[k] = fmin(x[k] + h, s->v[k].hi);
        xm[k] = fmax(x[k] - h, s->v[k].lo);
        double yp[NOUT], ym[NOUT];
        evaluate(c, xp, NULL);
        memcpy(yp, c->out, sizeof yp);
        evaluate(c, xm, NULL);
        memcpy(ym, c->out, sizeof ym);
        for (size_t t = 0; t < s->nt; t++) {
            int o = s->t[t].out;
            const char *key = outputs[o].key;
            json_t *e = json_object_get(sens, key);
            if (!e)
                json_object_set_new(sens, key, e = json_object());
            double d = (yp[o] - ym[o]) / (xp[k] - xm[k]), el = d * x[k] / base[o];
            json_object_set_new(e, s->v[k].name, isfinite(el) ? json_real(el) : json_null());
        }
    }
    memcpy(c->out, base, sizeof base);
    if (!c->ok)
        snprintf(msg, sizeof msg, "no design in the box: %s", c->why);
    else if (!feasible && json_array_size(active)) {
        used = strlen(msg);
        used += (size_t)snprintf(msg + used, sizeof msg - used, "%sstopped by: ",
                                 used ? "; " : "");
        size_t i;
        json_t *a;
        json_array_foreach(active, i, a)
            used += (size_t)snprintf(msg + used, sizeof msg - used, "%s%s at its %s (%g)",
                                     i ? ", " : "", json_string_value(json_object_get(a, "what")),
                                     json_string_value(json_object_get(a, "bound")),
                                     json_number_value(json_object_get(a, "value")));
    }
    json_t *geom = geometry_of(c, x);
    return json_pack("{s:o, s:o, s:o, s:o, s:o, s:o, s:b, s:I, s:s, s:{s:f, s:s, s:f, s:s}}",
                     "design", design, "geometry", geom, "targets", targets, "limits", limits,
                     "active", active, "sensitivity", sens, "feasible", feasible, "evaluations",
                     (json_int_t)c->nevals, "message", msg, "setting", "pressure_psi",
                     s->pressure_psi, "active", s->active, "drive", s->drive, "drive_is",
                     s->current ? "current" : "voltage");
}

/* Inputs:  P, geometry, s as mf_design_run says.
 * Returns: MF_OK with *doc, or the failure (err). */
int mf_design_run(const mf_params *P, const char *geometry, const mf_design_spec *s,
                  json_t **doc, mf_error *err)
{
    *doc = NULL;
    if (!s->nt || !s->nv)
        return mf_fail(err, MF_EINVAL, "design: needs at least one --target and one --vary");
    struct ctx c = {.P = P, .s = s};
    if (geometry) {
        json_error_t je;
        c.base = json_load_file(geometry, JSON_REJECT_DUPLICATES, &je);
        if (!json_is_object(c.base)) {
            json_decref(c.base);
            return mf_fail(err, MF_EINPUT, "%s:%d: expected a JSON object of geometry keys "
                                           "(docs/ACTUATOR.md): %s", geometry, je.line, je.text);
        }
    } else {
        c.base = json_object();
    }
    c.need[M_HEAT] = 1; /* the temperature limit always */
    for (size_t k = 0; k < s->nt; k++)
        c.need[outputs[s->t[k].out].model] = 1;
    for (size_t k = 0; k < s->nl; k++)
        c.need[outputs[s->l[k].out].model] = 1;
    unsigned n = (unsigned)s->nv;
    double u[MF_DESIGN_MAX], lo[MF_DESIGN_MAX], hi[MF_DESIGN_MAX], f = 0;
    for (unsigned k = 0; k < n; k++)
        u[k] = 0.5, lo[k] = 0, hi[k] = 1;
    /* the global stage over the box: DIRECT-L (Gablonsky and Kelley 2001),
     * the constraints a penalty */
    struct nl po = {&c, 0, 1};
    nlopt_opt g = nlopt_create(NLOPT_GN_DIRECT_L, n);
    int rc = MF_OK;
    if (!g) {
        json_decref(c.base);
        return mf_fail(err, MF_ENOMEM, "design: out of memory");
    }
    nlopt_set_lower_bounds(g, lo);
    nlopt_set_upper_bounds(g, hi);
    nlopt_set_min_objective(g, f_obj, &po);
    nlopt_set_maxeval(g, 120 * n);
    nlopt_optimize(g, u, &f);
    nlopt_destroy(g);
    /* the polish: COBYLA with the limits and the temperature held */
    struct nl pl = {&c, 0, 0}, pc[MF_DESIGN_MAX + 1];
    nlopt_opt l = nlopt_create(NLOPT_LN_COBYLA, n);
    if (l) {
        nlopt_set_lower_bounds(l, lo);
        nlopt_set_upper_bounds(l, hi);
        nlopt_set_min_objective(l, f_obj, &pl);
        for (size_t k = 0; k <= s->nl; k++) {
            pc[k] = (struct nl){&c, k, 0};
            nlopt_add_inequality_constraint(l, f_con, &pc[k], 1e-9);
        }
        nlopt_set_xtol_rel(l, 1e-9);
        nlopt_set_ftol_abs(l, 1e-14);
        nlopt_set_maxeval(l, 300);
        nlopt_set_initial_step1(l, 0.05);
        double ul[MF_DESIGN_MAX], fl = 0;
        memcpy(ul, u, n * sizeof *u);
        if (nlopt_optimize(l, ul, &fl) > 0) {
            /* kept when it holds the constraints at least as well */
            double x[MF_DESIGN_MAX];
            real_x(s, ul, x);
            evaluate(&c, x, NULL);
            int held = c.ok;
            for (size_t k = 0; held && k <= s->nl; k++)
                held = constraint(&c, k) <= 1e-6;
            if (held)
                memcpy(u, ul, n * sizeof *u);
        }
        nlopt_destroy(l);
    }
    double x[MF_DESIGN_MAX];
    real_x(s, u, x);
    json_t *docs[3] = {NULL, NULL, NULL};
    evaluate(&c, x, docs); /* the design with its intervals */
    *doc = result(&c, x, u, docs);
    for (int k = 0; k < 3; k++)
        json_decref(docs[k]);
    json_decref(c.base);
    if (!*doc)
        rc = mf_fail(err, MF_ENOMEM, "design: out of memory");
    return rc;
}
