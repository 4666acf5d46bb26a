/* libFuzzer target for the instrument-export reader: any byte string, with
 * any of the reading options, must be read or refused with a message, never
 * crash, leak or overrun.  The first byte chooses the options (kind, decimal
 * mark, delimiter, segment, a --map); the rest is the file, read from memory
 * and through the file path, its last quarter also written as the sidecar
 * FILE.meta (the path's own checks, the sidecar's parser) and parsed as an
 * import recipe (read/recipe.c): applied, the body read with it, and the
 * recipe of what was read written back.
 * Build: make fuzz; run: build/fuzz/fuzz_import tests/fuzz/corpus_import */
#include <stddef.h>
#include <stdint.h>

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "matfit/import.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    static const char *const kinds[] = {NULL, "dsc", "tma", "tensile", "resistance",
                                        "uniaxial", "joule", "bending"};
    static const char *const segs[] = {NULL, "1", "heating", "cooling", "last-heating",
                                       "all", "2", "9"};
    static const char *const maps[] = {"heat_flow_mW=Value*0.001", "temperature_C=T"};
    static const char *const meta[] = {"mass_mg=5", "rate_C_per_min=10",
                                       "initial_height_mm=1", "temperature_C=23",
                                       "width_mm=1", "thickness_mm=1", "length_mm=1"};
    uint8_t c = data[0];
    mf_read_opts o = {0};
    o.kind = kinds[c & 7];
    o.decimal = (c >> 3 & 3) == 1 ? ',' : (c >> 3 & 3) == 2 ? '.' : 0;
    o.delimiter = (c >> 5 & 1) ? ';' : 0;
    o.segment = segs[(c >> 6 & 3) * 2 % 8];
    o.map = maps;
    o.nmap = c & 0x80 ? 2 : 0;
    o.meta = meta;
    o.nmeta = c & 0x40 ? 7 : 0;
    for (unsigned flags = 0; flags < 2; flags++) {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        unsigned fl = flags ? MF_READ_LENIENT | MF_READ_ANY_KIND : 0;
        if (mf_dataset_open_mem("fuzz.txt", (const char *)data + 1, size - 1, &o, fl, &ds,
                                &err) == MF_OK) {
            const mf_source *s = mf_dataset_source(ds);
            for (size_t k = 0; s && k < s->nsegments; k++)
                (void)s->segments[k].type;
            for (size_t j = 0; j < mf_dataset_ncols(ds); j++)
                (void)mf_dataset_column(ds, mf_dataset_colname(ds, j), NULL);
            (void)mf_dataset_missing(ds, &err);
            mf_dataset_free(ds);
        }
    }
    size_t body = size - 1, side = body / 4;
    /* the last quarter as a recipe: refused with a message, or applied */
    mf_read_config *rc = mf_read_config_alloc();
    mf_error rerr = {0};
    if (rc && mf_read_config_recipe_mem(rc, "fuzz.recipe.json", (const char *)data + 1 + body - side,
                                        side, &rerr) == MF_OK) {
        mf_dataset *ds = NULL;
        if (mf_dataset_open_mem("fuzz.txt", (const char *)data + 1, body - side,
                                mf_read_config_opts(rc), MF_READ_LENIENT, &ds, &rerr) == MF_OK) {
            free(mf_dataset_recipe(ds, mf_read_config_opts(rc)));
            mf_dataset_free(ds);
        }
    }
    mf_read_config_free(rc);
    /* through the path, with a sidecar (in a folder of its own: a folder's
     * recipes are looked for beside every file) */
    static char path[96], sidecar[104];
    if (!path[0]) {
        char dir[] = "/tmp/mf_fuzz_import_XXXXXX";
        if (!mkdtemp(dir))
            return 0;
        snprintf(path, sizeof path, "%s/f.txt", dir);
        snprintf(sidecar, sizeof sidecar, "%s.meta", path);
    }
    FILE *fp = fopen(path, "wb"), *mp = fopen(sidecar, "wb");
    if (fp && mp) {
        fwrite(data + 1, 1, body - side, fp);
        fwrite(data + 1 + body - side, 1, side, mp);
        fclose(fp);
        fclose(mp);
        mf_error err = {0};
        mf_dataset *ds = NULL;
        if (mf_dataset_open(path, &o, 0, &ds, &err) == MF_OK)
            mf_dataset_free(ds);
    } else {
        if (fp)
            fclose(fp);
        if (mp)
            fclose(mp);
    }
    remove(path);
    remove(sidecar);
    return 0;
}
