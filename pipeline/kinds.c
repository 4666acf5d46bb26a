/* The fit kinds, in the batch's order (matfit/fitkind.h). */
#include "matfit/fitkind.h"

#include <stddef.h>

const mf_fitkind *const mf_fitkinds[] = {&mf_fitkind_dsc,         &mf_fitkind_modulus,
                                         &mf_fitkind_joule,       &mf_fitkind_tma,
                                         &mf_fitkind_resistivity, &mf_fitkind_ogden, NULL};
