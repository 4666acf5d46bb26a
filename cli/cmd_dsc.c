/* matfit dsc FILE...: glass transition and thermal events by DSC. */
#include "cli_fit.h"


const char cmd_dsc_usage[] =
    "Usage: matfit dsc [OPTIONS] FILE...\n"
    "Analyse DSC heating scans (test = dsc): the glass transition by\n"
    "ASTM E1356 / ISO 11357-2 (onset, midpoint, inflection, end, delta cp),\n"
    "every other thermal event by ISO 11357-3 (exotherms and endotherms with\n"
    "onset, peak, end and enthalpy; overlapping peaks separated), the\n"
    "crystallinity Xc = (dHm - dHcc)/(w*dH100), and cp(T) over the baseline\n"
    "regions. The heat-flow sign comes from the 'exo' metadata.\n"
    "\n"
    "  --filler-fraction F   filler mass fraction, w = 1 - F (default: the\n"
    "                        file's filler_fraction metadata, else 0, said)\n"
    "  --dh100 H             enthalpy of 100 % crystalline polymer, J/g\n"
    "                        (default 93, PLA)\n"
    "  --threshold K         event detection threshold in noise sd (default 6)\n"
    "  --tg-before A:B, --tg-after A:B\n"
    "                        baseline ranges for the glass transition, degC\n"
    "  --write-params FILE   add tg_dsc, delta_cp, cp and crystallinity to FILE\n"
    CLI_FIT_USAGE_TAIL;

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
    return cli_run_fits(&mf_fitkind_dsc, argc, argv, extra, NULL, &o);
}
