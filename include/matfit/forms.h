/* matfit — the functional forms a parameter file can hold.
 *
 * A temperature-dependent quantity is stored as a named form and its
 * parameters, so that the actuator model and `matfit eval` evaluate exactly
 * what the fit fitted.  Temperatures are in °C; forms that need absolute
 * temperature convert to kelvin themselves.
 */
#ifndef MATFIT_FORMS_H
#define MATFIT_FORMS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MF_FORM_MAXP 10

typedef struct mf_form {
    const char *name;
    size_t npar;
    const char *par[MF_FORM_MAXP];
    const char *equation; /* as written in docs/PARAMS.md */
    double (*eval)(const double *p, double x);
    /* g[k] = ∂y/∂p[k] at x, analytically (for the fits' Jacobians) */
    void (*grad)(const double *p, double x, double *g);
} mf_form;

/* The form of that name (a static table: never freed), or NULL. */
const mf_form *mf_form_find(const char *name);
size_t mf_form_count(void);
const mf_form *mf_form_at(size_t i);

#ifdef __cplusplus
}
#endif

#endif
