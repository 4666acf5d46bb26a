// Every public header from C++ (g++, -Wall -Werror): it compiles, and a
// program that calls the library links and runs (extern "C" in each
// header).  make check builds and runs it (check-cxx).
#include "matfit/actuator.h"
#include "matfit/atomic.h"
#include "matfit/batch.h"
#include "matfit/calibrate.h"
#include "matfit/check.h"
#include "matfit/consistency.h"
#include "matfit/constants.h"
#include "matfit/dataset.h"
#include "matfit/diagnose.h"
#include "matfit/diagnosis.h"
#include "matfit/dsc.h"
#include "matfit/error.h"
#include "matfit/export.h"
#include "matfit/fitkind.h"
#include "matfit/forms.h"
#include "matfit/guard.h"
#include "matfit/hyperelastic.h"
#include "matfit/import.h"
#include "matfit/joule.h"
#include "matfit/json.h"
#include "matfit/lsq.h"
#include "matfit/memtext.h"
#include "matfit/modulus.h"
#include "matfit/noise.h"
#include "matfit/ogden.h"
#include "matfit/params.h"
#include "matfit/plausible.h"
#include "matfit/predict.h"
#include "matfit/report.h"
#include "matfit/report_actuator.h"
#include "matfit/report_diagnose.h"
#include "matfit/report_electrical.h"
#include "matfit/report_mechanical.h"
#include "matfit/report_thermal.h"
#include "matfit/resistivity.h"
#include "matfit/sha256.h"
#include "matfit/slurp.h"
#include "matfit/stats.h"
#include "matfit/strd.h"
#include "matfit/tma.h"
#include "matfit/version.h"
#include "matfit/warning.h"

#include <cstdio>
#include <cstring>

int main()
{
    mf_error err = {};
    mf_dataset *ds = nullptr;
    if (mf_dataset_open("datasets/cpla-ref/tma.csv", nullptr, 0, &ds, &err) != MF_OK) {
        std::fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    mf_tma_result *r = nullptr;
    int rc = mf_tma_fit(ds, nullptr, &r, &err);
    double tg = rc == MF_OK ? r->break_C : 0;
    mf_tma_result_free(r);
    mf_dataset_free(ds);
    if (rc != MF_OK || !(tg > 40 && tg < 70)) {
        std::fprintf(stderr, "C++: the TMA fit from C++ gave rc %d, Tg %g\n", rc, tg);
        return 1;
    }
    int cls = mf_class_of_name("CPLA");
    std::printf("cxx: the headers compile as C++ and link: Tg %.2f degC, class %s\n", tg,
                mf_class_name(cls));
    return cls == MF_CLASS_POLYMER ? 0 : 1;
}
