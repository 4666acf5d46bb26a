/* The activation and locking protocol in time (include/matfit/actuator.h:
 * mf_transient_run): the hinge's heating history, the joints under the
 * held pressure, the release. */
#include "matfit/actuator.h"

#include <math.h>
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
    for (int j = 0; j < MF_HINGES_MAX; j++)
        free(r->joint[j]);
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
