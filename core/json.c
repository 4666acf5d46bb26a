/* JSON documents as text (include/matfit/json.h). */
#include "matfit/json.h"

#include <math.h>

#include <stdlib.h>

char *mf_json_text(json_t *doc)
{
    if (!doc)
        return NULL;
    char *s = json_dumps(doc, MF_JSON_FLAGS);
    json_decref(doc);
    return s;
}

void mf_free(void *p) { free(p); }

json_t *mf_json_num(double v) { return isfinite(v) ? json_real(v) : json_null(); }
