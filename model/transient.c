/* The activation and locking protocol in time (include/matfit/actuator.h:
 * mf_transient_run): the hinge's heating history, the joints under the
 * held pressure, the release. */
#include "matfit/actuator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_transient_result_free(mf_transient_result *r)
{
    if (!r)
        return;
    free(r->t);
    free(r->I);
    free(r->T);
    free(r->E);
    free(r->p);
    for (int j = 0; j < MF_HINGES_MAX; j++) {
        free(r->joint[j]);
        free(r->T_each[j]);
        free(r->I_each[j]);
    }
    free(r);
}

int mf_transient_run(const mf_materials *m, const mf_actuator *a, const mf_bending_options *o,
                     const mf_transient_options *to, mf_transient_result **out,
                     mf_error *err)
{
    *out = NULL;
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    mf_heating_result *h = NULL;
    int rc = mf_heating_run(m, a, &g, &to->ho, &h, err);
    if (rc != MF_OK)
        return rc;
    mf_transient_result *r = calloc(1, sizeof *r);
    size_t n = h->n;
    if (r) {
        r->n = n;
        r->t = malloc(n * sizeof *r->t);
        r->I = malloc(n * sizeof *r->I);
        r->T = malloc(n * sizeof *r->T);
        r->E = malloc(n * sizeof *r->E);
        r->p = malloc(n * sizeof *r->p);
        r->nhinges = a->nhinges;
        for (int j = 0; j < a->nhinges; j++)
            r->joint[j] = malloc(n * sizeof *r->joint[j]);
    }
    int nomem = !r || !r->t || !r->I || !r->T || !r->E || !r->p;
    for (int j = 0; r && j < a->nhinges; j++)
        nomem |= !r->joint[j];
    if (nomem) {
        mf_heating_result_free(h);
        mf_transient_result_free(r);
        return mf_fail(err, MF_ENOMEM, "transient: out of memory");
    }
    r->time_to_tg_s = h->time_to_tg_s;
    r->max_T = -HUGE_VAL;
    r->silicone_stretch = 1;
    double held[MF_HINGES_MAX] = {0};
    int released = 0; /* a step after the release has been computed */
    for (size_t k = 0; k < n && rc == MF_OK; k++) {
        double T = h->T[k];
        int on = h->t[k] < to->release_s;
        r->t[k] = h->t[k];
        r->I[k] = h->I[k];
        r->T[k] = T;
        r->p[k] = on ? to->pressure_Pa : 0;
        if ((rc = mf_quantity_eval(&m->E, T, &r->E[k], err)) != MF_OK)
            break;
        mf_bending_options bo = *o;
        if (on) {
            if (T >= r->max_T) {
                /* warming under the pressure: elastic at its temperature */
                r->max_T = T;
                bo.hinge_T_C = T;
                mf_bending_row row;
                if ((rc = mf_bending_predict(m, a, &bo, to->pressure_Pa, to->active, &row,
                                             err)) != MF_OK)
                    break;
                memcpy(held, row.joint_deg, sizeof held);
                r->silicone_stretch = fmax(r->silicone_stretch, row.silicone_stretch);
            }
            /* cooling under it: the shape is held by the glass that forms */
            for (int j = 0; j < a->nhinges; j++)
                r->joint[j][k] = held[j];
        } else {
            /* released: the lock model for a hinge bent at its highest
             * temperature and cooled under the pressure to this one (its
             * cold one).  Only the glass formed under the pressure holds
             * the bend: released hot, before any formed, the hinge springs
             * back.  Cooling further unloaded, the new glass forms
             * stress-free in the released shape and holds it (the joint
             * never regrows); reheated, the glass that held it softens
             * and the joint relaxes: the least value so far stands. */
            mf_actuator ak = *a;
            ak.ambient_C = T;
            bo.hinge_T_C = r->max_T > -HUGE_VAL ? r->max_T : T;
            bo.joints_only = 1; /* the locked joints; no payload at each step */
            mf_lock_result lr;
            if ((rc = mf_lock_predict(m, &ak, &bo, to->pressure_Pa, to->active, &lr, err)) !=
                MF_OK)
                break;
            for (int j = 0; j < a->nhinges; j++) {
                double v = (to->active & (1u << j)) ? fmax(0, lr.locked_deg[j]) : 0;
                if (released)
                    v = fmin(v, r->joint[j][k - 1]);
                r->joint[j][k] = v;
            }
            released = 1;
        }
    }
    mf_heating_result_free(h);
    if (rc != MF_OK) {
        mf_transient_result_free(r);
        return rc;
    }
    for (int j = 0; j < a->nhinges; j++)
        r->locked_deg[j] = r->joint[j][n - 1];
    *out = r;
    return MF_OK;
}

int mf_transient_run_each(const mf_materials *m, const mf_actuator *a,
                          const mf_bending_options *o, const mf_transient_options *to,
                          const double *drive, size_t ndrive, mf_transient_result **out,
                          mf_error *err)
{
    *out = NULL;
    if (ndrive != (size_t)a->nhinges)
        return mf_fail(err, MF_EINVAL, "transient: %zu drives, one per hinge, for an actuator "
                       "of %d hinges", ndrive, a->nhinges);
    mf_transient_result *acc = NULL;
    unsigned done = 0;
    double hottest = -HUGE_VAL;
    for (size_t h = 0; h < ndrive; h++) {
        if (!(drive[h] > 0) || (done & (1u << h)))
            continue;
        /* every hinge of this drive value in one run */
        unsigned set = 0;
        for (size_t k = h; k < ndrive; k++)
            if (drive[k] == drive[h])
                set |= 1u << k;
        mf_transient_options t1 = *to;
        t1.ho.value = drive[h];
        t1.active = set;
        mf_transient_result *r = NULL;
        int rc = mf_transient_run(m, a, o, &t1, &r, err);
        if (rc != MF_OK) {
            mf_transient_result_free(acc);
            char why[sizeof err->msg];
            snprintf(why, sizeof why, "%s", err ? err->msg : mf_strstatus(rc));
            return mf_fail(err, rc, "transient: hinge %zu at %g %s: %s", h + 1, drive[h],
                           to->ho.drive == MF_DRIVE_VOLTAGE ? "V" : "A", why);
        }
        int first = !acc;
        if (first) {
            acc = r;
        } else if (r->n != acc->n) {
            mf_transient_result_free(r);
            mf_transient_result_free(acc);
            return mf_fail(err, MF_EINVAL, "transient: the hinges' histories differ in length");
        }
        /* this run's hinges: their joints, temperatures and currents */
        for (size_t k = 0; k < ndrive; k++) {
            if (!(set & (1u << k)))
                continue;
            if (!first) {
                double *tmp = acc->joint[k];
                acc->joint[k] = r->joint[k];
                r->joint[k] = tmp;
                acc->locked_deg[k] = r->locked_deg[k];
            }
            acc->T_each[k] = malloc(r->n * sizeof *acc->T_each[k]);
            acc->I_each[k] = malloc(r->n * sizeof *acc->I_each[k]);
            if (!acc->T_each[k] || !acc->I_each[k]) {
                if (!first)
                    mf_transient_result_free(r);
                mf_transient_result_free(acc);
                return mf_fail(err, MF_ENOMEM, "transient: out of memory");
            }
            memcpy(acc->T_each[k], r->T, r->n * sizeof *r->T);
            memcpy(acc->I_each[k], r->I, r->n * sizeof *r->I);
        }
        acc->silicone_stretch = fmax(acc->silicone_stretch, r->silicone_stretch);
        if (!first && isfinite(r->time_to_tg_s) &&
            !(acc->time_to_tg_s <= r->time_to_tg_s))
            acc->time_to_tg_s = r->time_to_tg_s;
        /* the aggregate series: the hottest hinge's */
        if (r->max_T > hottest) {
            hottest = r->max_T;
            if (!first) {
                double *sw[4][2] = {{acc->I, r->I}, {acc->T, r->T}, {acc->E, r->E},
                                    {acc->t, r->t}};
                for (int q = 0; q < 4; q++)
                    memcpy(sw[q][0], sw[q][1], r->n * sizeof *r->T);
                acc->max_T = r->max_T;
            }
        }
        if (!first)
            mf_transient_result_free(r);
        done |= set;
    }
    if (!acc)
        return mf_fail(err, MF_EINVAL, "transient: no hinge driven");
    *out = acc;
    return MF_OK;
}
