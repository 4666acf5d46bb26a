/* Warnings as data (include/matfit/warning.h). */
#include "matfit/warning.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void mf_warnings_free(mf_warnings *w)
{
    for (size_t i = 0; i < w->n; i++)
        free(w->w[i].message);
    free(w->w);
    free(w->joined);
    memset(w, 0, sizeof *w);
}

static int push(mf_warnings *w, int severity, const char *quantity, char *msg)
{
    if (w->n == w->cap) {
        size_t c = w->cap ? 2 * w->cap : 4;
        mf_warning *nw = realloc(w->w, c * sizeof *nw);
        if (!nw) {
            free(msg);
            w->nomem = 1;
            return -1;
        }
        w->w = nw;
        w->cap = c;
    }
    mf_warning *x = &w->w[w->n++];
    x->severity = severity;
    snprintf(x->quantity, sizeof x->quantity, "%s", quantity ? quantity : "");
    x->message = msg;
    free(w->joined);
    w->joined = NULL;
    return 0;
}

int mf_warn(mf_warnings *w, int severity, const char *quantity, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int len = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *msg = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (!msg) {
        w->nomem = 1;
        return -1;
    }
    va_start(ap, fmt);
    vsnprintf(msg, (size_t)len + 1, fmt, ap);
    va_end(ap);
    return push(w, severity, quantity, msg);
}

const char *mf_warnings_str(mf_warnings *w)
{
    static const char lost[] = "(a warning was lost: out of memory)";
    if (w->joined)
        return w->joined;
    size_t len = 1 + (w->nomem ? sizeof lost + 2 : 0);
    for (size_t i = 0; i < w->n; i++)
        len += strlen(w->w[i].message) + 2;
    if (!w->n && !w->nomem)
        return "";
    w->joined = malloc(len);
    if (!w->joined)
        return w->n ? w->w[0].message : lost;
    size_t o = 0;
    for (size_t i = 0; i < w->n; i++)
        o += (size_t)snprintf(w->joined + o, len - o, "%s%s", i ? "; " : "", w->w[i].message);
    if (w->nomem)
        snprintf(w->joined + o, len - o, "%s%s", o ? "; " : "", lost);
    return w->joined;
}

int mf_warnings_append(mf_warnings *dst, const mf_warnings *src)
{
    for (size_t i = 0; i < src->n; i++) {
        char *m = strdup(src->w[i].message);
        if (!m || push(dst, src->w[i].severity, src->w[i].quantity, m) != 0) {
            dst->nomem = 1;
            return -1;
        }
    }
    return 0;
}
