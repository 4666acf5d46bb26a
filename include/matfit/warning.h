/* matfit — what a fit's data do not support, as data: each warning has a
 * severity, the parameter quantity it concerns ("" for the fit as a whole)
 * and its message.  Every fit result carries a list; the text report, the
 * JSON documents and the HTML report show the same list.  No cap: the list
 * grows (an allocation failure is remembered in nomem and said by the
 * joined text). */
#ifndef MATFIT_WARNING_H
#define MATFIT_WARNING_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum mf_severity {
    MF_SEV_NOTE = 0,    /* worth knowing, the result stands */
    MF_SEV_WARNING = 1  /* the data do not support all of the result */
};

typedef struct mf_warning {
    int severity;       /* enum mf_severity */
    char quantity[48];  /* a parameter-file quantity, "" for the fit */
    char *message;      /* owned */
} mf_warning;

typedef struct mf_warnings {
    size_t n, cap;
    mf_warning *w;      /* [n] */
    int nomem;          /* a warning could not be kept */
    char *joined;       /* cache of mf_warnings_str (owned) */
} mf_warnings;

/* A zeroed list is an empty one; mf_warnings_free releases it (and leaves
 * it empty). */
void mf_warnings_free(mf_warnings *w);
/* Appends a warning (the message formatted); 0, or −1 when out of memory
 * (then nomem is set and the list is otherwise unchanged). */
int mf_warn(mf_warnings *w, int severity, const char *quantity, const char *fmt, ...)
    __attribute__((format(__printf__, 4, 5)));
/* Every message, "; "-separated ("" when none); owned by the list, valid
 * until it changes. */
const char *mf_warnings_str(mf_warnings *w);
/* Copies src's warnings onto the end of dst; 0 or −1 (out of memory). */
int mf_warnings_append(mf_warnings *dst, const mf_warnings *src);

#ifdef __cplusplus
}
#endif

#endif
