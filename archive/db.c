/* What both archive connections share (archive/db.h). */
#include "db.h"

#include <stdio.h>
#include <stdlib.h>

void mf_db_rows_free(mf_db_rows *r)
{
    if (!r)
        return;
    for (size_t k = 0; k < r->nrow * r->ncol; k++)
        free(r->cell[k]);
    free(r->cell);
    r->cell = NULL;
    r->nrow = r->ncol = 0;
}

const char *mf_db_cell(const mf_db_rows *r, size_t i, size_t j)
{
    return r && i < r->nrow && j < r->ncol ? r->cell[i * r->ncol + j] : NULL;
}

int mf_db_commit(mf_db *db, mf_error *err)
{
    return db->exec(db, "COMMIT", 0, NULL, NULL, err);
}

void mf_db_rollback(mf_db *db)
{
    db->exec(db, "ROLLBACK", 0, NULL, NULL, NULL);
}
