/* libFuzzer target for the JSON and sidecar inputs beside the raw files:
 * the first byte chooses the input, the rest is its text —
 *   0: an actuator geometry (--geometry, mf_actuator_parse);
 *   1: a sidecar FILE.meta beside a small export, read as `batch` reads
 *      it (mf_dataset_open; the files in a scratch folder of the run);
 *   2: a tolerance file (mf_tolerances_parse), then the gate with it on
 *      tests/data/sample_params.json against itself (mf_check_json).
 * (The parameter file has its own target, fuzz_params.)
 * Build: make fuzz; run: build/fuzz/fuzz_json tests/fuzz/corpus_json */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "matfit/actuator.h"
#include "matfit/check.h"
#include "matfit/import.h"

static char dir[] = "/tmp/mf_fuzz_json_XXXXXX", export_path[64], meta_path[80];

static void cleanup(void)
{
    unlink(meta_path);
    unlink(export_path);
    rmdir(dir);
}

static void setup(void)
{
    if (export_path[0] || !mkdtemp(dir))
        return;
    atexit(cleanup);
    snprintf(export_path, sizeof export_path, "%s/log.txt", dir);
    snprintf(meta_path, sizeof meta_path, "%s.meta", export_path);
    FILE *fp = fopen(export_path, "w");
    if (!fp)
        return;
    fputs("Time (s)\tTemperature (degC)\tHeat Flow (mW)\n", fp);
    for (int i = 0; i < 80; i++)
        fprintf(fp, "%d\t%.2f\t%.4f\n", i, 30 + 0.5 * i, -1 - 0.01 * i);
    fclose(fp);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    mf_error err = {0};
    if (data[0] % 3 == 2) {
        static mf_params *P;
        if (!P && mf_params_read("tests/data/sample_params.json", &P, &err) != MF_OK)
            return 0;
        json_t *tol = NULL;
        if (mf_tolerances_parse("fuzz.json", (const char *)data + 1, size - 1, &tol, &err) ==
            MF_OK) {
            json_decref(mf_check_json(P, P, tol, 1, "new", "ref"));
            json_decref(tol);
        }
        return 0;
    }
    if (data[0] % 3 == 0) {
        mf_actuator a;
        mf_actuator_default(&a);
        (void)mf_actuator_parse("fuzz.json", (const char *)data + 1, size - 1, &a, &err);
        return 0;
    }
    setup();
    FILE *fp = export_path[0] ? fopen(meta_path, "wb") : NULL;
    if (!fp)
        return 0;
    fwrite(data + 1, 1, size - 1, fp);
    fclose(fp);
    mf_dataset *ds = NULL;
    if (mf_dataset_open(export_path, NULL, 0, &ds, &err) == MF_OK)
        mf_dataset_free(ds);
    return 0;
}
