/* libFuzzer target for the fits on whatever the reader accepts: any byte
 * string read as the kind its first byte chooses, then that kind's fit,
 * must give a result or a message, never crash, leak, overrun or hang.
 * Build: make fuzz; run: build/fuzz/fuzz_fits tests/fuzz/corpus_dataset */
#include <stddef.h>
#include <stdint.h>

#include "matfit/dsc.h"
#include "matfit/hyperelastic.h"
#include "matfit/import.h"
#include "matfit/joule.h"
#include "matfit/modulus.h"
#include "matfit/resistivity.h"
#include "matfit/tma.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2 || size > 4096)
        return 0;
    static const char *const kinds[] = {"dsc", "tma", "tensile", "resistance", "uniaxial",
                                        "joule"};
    const char *kind = kinds[data[0] % 6];
    mf_read_opts o = {0};
    o.kind = kind;
    mf_dataset *ds = NULL;
    mf_error err = {0};
    if (mf_dataset_open_mem("fuzz.txt", (const char *)data + 1, size - 1, &o, 0, &ds,
                            &err) != MF_OK)
        return 0;
    const char *k = mf_dataset_kind(ds);
    if (k[0] == 'd' && k[1] == 's') {
        mf_dsc_result *r = NULL;
        if (mf_dsc_fit(ds, NULL, &r, &err) == MF_OK)
            mf_dsc_result_free(r);
    } else if (k[0] == 't' && k[1] == 'm') {
        mf_tma_result *r = NULL;
        if (mf_tma_fit(ds, NULL, &r, &err) == MF_OK)
            mf_tma_result_free(r);
    } else if (k[0] == 't') {
        mf_specimen sp;
        (void)mf_specimen_fit(ds, NULL, &sp, &err);
    } else if (k[0] == 'r') {
        mf_resistivity_result *r = NULL;
        if (mf_resistivity_fit(ds, NULL, &r, &err) == MF_OK)
            mf_resistivity_result_free(r);
    } else if (k[0] == 'u') {
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        mf_hyper_options ho;
        mf_hyper_options_default(&ho);
        ho.terms = 1; /* one model: the fuzzer's time goes to inputs */
        mf_hyper_result hr = {0};
        if (mf_hyper_data_add(&d, ds, &err) == MF_OK)
            (void)mf_hyper_fit(&d, &ho, &hr, &err);
        mf_hyper_result_clear(&hr);
        mf_hyper_data_free(&d);
    } else if (k[0] == 'j') {
        mf_joule_options jo;
        mf_joule_options_default(&jo);
        jo.n_starts = 1;
        mf_joule_result *r = NULL;
        if (mf_joule_fit(ds, &jo, &r, &err) == MF_OK)
            mf_joule_result_free(r);
    }
    mf_dataset_free(ds);
    return 0;
}
