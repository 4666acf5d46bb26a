/* JSON documents as text (include/matfit/json.h). */
#include "matfit/json.h"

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
