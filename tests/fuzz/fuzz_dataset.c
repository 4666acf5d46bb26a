/* libFuzzer target for the raw-data reader: any byte string must be read
 * or refused with a message, never crash, leak or overrun.
 * Build: make fuzz; run: build/fuzz/fuzz_dataset tests/fuzz/corpus_dataset */
#include <stddef.h>
#include <stdint.h>

#include "matfit/dataset.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mf_error err = {0};
    mf_dataset *ds = NULL;
    for (unsigned flags = 0; flags < 2; flags++) {
        if (mf_dataset_read_mem("fuzz.csv", (const char *)data, size, flags,
                                &ds, &err) == MF_OK) {
            /* exercise the accessors on whatever was accepted */
            for (size_t j = 0; j < mf_dataset_ncols(ds); j++)
                (void)mf_dataset_column(ds, mf_dataset_colname(ds, j), NULL);
            (void)mf_dataset_column(ds, "stretch", NULL);
            (void)mf_dataset_column(ds, "pressure_psi", NULL);
            double v;
            for (size_t i = 0; i < mf_dataset_nmeta(ds); i++)
                (void)mf_dataset_meta_number(ds, mf_dataset_meta_key(ds, i), &v,
                                             &err);
            mf_dataset_free(ds);
        }
    }
    return 0;
}
