/* matfit tma FILE...: thermal expansion below and above Tg (ASTM E831). */
#include "cli_fit.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

const char cmd_tma_usage[] =
    "Usage: matfit tma [OPTIONS] FILE...\n"
    "Fit TMA heating runs (test = tma) by ASTM E831: strain dL/L0 against\n"
    "temperature, the coefficients of linear thermal expansion below and\n"
    "above the transition from a segmented fit of two lines (sharp, or\n"
    "smoothly blended: chosen by BIC) with standard errors, Tg by TMA as the\n"
    "intersection, and the linear ranges found from the data.\n"
    "\n"
    "  --break T             start the break search at T degC\n"
    "  --write-params FILE   add cte_below, cte_above and tg_tma to FILE\n"
    CLI_FIT_USAGE_TAIL;

int cmd_tma(int argc, char **argv)
{
    static const struct option extra[] = {
        {"break", required_argument, NULL, 'b'}, {0, 0, 0, 0}};
    mf_tma_options o;
    mf_tma_options_default(&o);
    return cli_run_fits(&mf_fitkind_tma, argc, argv, extra, NULL, &o);
}
