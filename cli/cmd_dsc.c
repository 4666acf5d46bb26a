/* matfit dsc FILE...: glass transition and thermal events by DSC. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

const char cmd_dsc_usage[] =
    "Usage: matfit dsc [OPTIONS] FILE...\n"
    "Analyse DSC heating scans (test = dsc): the glass transition by\n"
    "ASTM E1356 / ISO 11357-2 (onset, midpoint, inflection, end, delta cp),\n"
    "every other thermal event by ISO 11357-3 (exotherms and endotherms with\n"
    "onset, peak, end and enthalpy; overlapping peaks separated), the\n"
    "crystallinity Xc = (dHm - dHcc)/(w*dH100), and cp(T) over the baseline\n"
    "regions. The heat-flow sign comes from the 'exo' metadata.\n"
    "\n"
    "  --filler-fraction F   filler mass fraction, w = 1 - F (default 0)\n"
    "  --dh100 H             enthalpy of 100 % crystalline polymer, J/g\n"
    "                        (default 93, PLA)\n"
    "  --threshold K         event detection threshold in noise sd (default 6)\n"
    "  --tg-before A:B, --tg-after A:B\n"
    "                        baseline ranges for the glass transition, degC\n"
    "  --write-params FILE   add tg_dsc, delta_cp, cp and crystallinity to FILE\n"
    CLI_FIT_USAGE_TAIL;

static int range_arg(const char *arg, double *v)
{
    char *end;
    v[0] = strtod(arg, &end);
    if (end == arg || *end != ':')
        return CLI_USAGE;
    const char *b = end + 1;
    v[1] = strtod(b, &end);
    if (end == b || *end || !(v[1] > v[0]))
        return CLI_USAGE;
    return CLI_OK;
}

static int dopt(int opt, const char *arg, void *ctx)
{
    mf_dsc_options *o = ctx;
    switch (opt) {
    case 'f':
        if (cli_number("dsc", "--filler-fraction", arg, &o->filler_fraction))
            return CLI_USAGE;
        if (o->filler_fraction < 0 || o->filler_fraction >= 1)
            return cli_usage("dsc", "--filler-fraction must be in [0, 1)");
        return CLI_OK;
    case 'H':
        if (cli_number("dsc", "--dh100", arg, &o->dh100) || !(o->dh100 > 0))
            return cli_usage("dsc", "--dh100 takes a positive number");
        o->dh100_set = 1;
        return CLI_OK;
    case 'k':
        if (cli_number("dsc", "--threshold", arg, &o->threshold) ||
            !(o->threshold > 0))
            return cli_usage("dsc", "--threshold takes a positive number");
        return CLI_OK;
    case 'b':
        return range_arg(arg, o->tg_before) == CLI_OK
                   ? CLI_OK
                   : cli_usage("dsc", "--tg-before takes A:B with A < B");
    case 'a':
        return range_arg(arg, o->tg_after) == CLI_OK
                   ? CLI_OK
                   : cli_usage("dsc", "--tg-after takes A:B with A < B");
    default: return CLI_USAGE;
    }
}

int cmd_dsc(int argc, char **argv)
{
    static const struct option extra[] = {
        {"filler-fraction", required_argument, NULL, 'f'},
        {"dh100", required_argument, NULL, 'H'},
        {"threshold", required_argument, NULL, 'k'},
        {"tg-before", required_argument, NULL, 'b'},
        {"tg-after", required_argument, NULL, 'a'},
        {0, 0, 0, 0}};
    mf_dsc_options o;
    mf_dsc_options_default(&o);
    return cli_run_fits(&mf_fitkind_dsc, argc, argv, extra, dopt, &o);
}
