/* Reports written to memory (include/matfit/memtext.h). */
#include "matfit/memtext.h"

#include <stdlib.h>

char *mf_memtext(void (*write)(FILE *fp, const void *ctx), const void *ctx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        return NULL;
    write(fp, ctx);
    if (fclose(fp) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}
