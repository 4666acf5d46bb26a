// Every public header from C++ (g++, -Wall -Werror): it compiles, and a
// program that calls the library links and runs (extern "C" in each
// header).  make check builds and runs it (check-cxx).
#include "all_headers.h" // every public header, listed by make check-cxx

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
