/* libFuzzer target for the parameter-file parser and validator.
 * Build: make fuzz; run: build/fuzz/fuzz_params tests/fuzz/corpus_params */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "matfit/params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mf_error err = {0};
    mf_params *P = NULL;
    if (mf_params_parse("fuzz.json", (const char *)data, size, &P, &err) ==
        MF_OK) {
        for (size_t i = 0; i < mf_params_count(P); i++) {
            mf_quantity q;
            if (mf_params_get(P, mf_params_name(P, i), &q, &err) == MF_OK) {
                double y;
                (void)mf_quantity_eval(&q, 25.0, &y, &err);
                (void)mf_quantity_eval_se(&q, 25.0);
            }
        }
        free(mf_params_dumps(P));
        mf_params_free(P);
    }
    return 0;
}
