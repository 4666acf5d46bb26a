/* matfit COMMAND [OPTIONS] FILES...: the front end. */
#include "cli.h"

#include <gsl/gsl_errno.h>
#include <malloc.h>
#include <signal.h>
#include <string.h>

#include "matfit/version.h"

#define COMMAND(name)                                                          \
    int cmd_##name(int, char **);                                              \
    extern const char cmd_##name##_usage[];
COMMAND(info)
COMMAND(eval)
COMMAND(params)
COMMAND(strd)
COMMAND(resistivity)
COMMAND(joule)
COMMAND(dsc)
COMMAND(tma)
COMMAND(modulus)
COMMAND(ogden)
COMMAND(predict)
COMMAND(diagnose)
COMMAND(calibrate)
COMMAND(batch)
COMMAND(check)
COMMAND(export)
COMMAND(archive)
COMMAND(trend)
COMMAND(design)
#undef COMMAND

static const struct cli_command commands[] = {
    {"batch", cmd_batch, "a filament batch end to end: every fit, the "
     "parameter file, the model, the report", cmd_batch_usage},
    {"check", cmd_check, "compare a batch's parameters with a reference (CI gate)",
     cmd_check_usage},
    {"archive", cmd_archive, "every batch on record: add, list, show, export, remove",
     cmd_archive_usage},
    {"trend", cmd_trend, "a quantity's control chart across the archive's lots",
     cmd_trend_usage},
    {"design", cmd_design, "the actuator designed to targets (NLopt on the model)",
     cmd_design_usage},
    {"export", cmd_export, "material cards for CalculiX, Abaqus, ANSYS",
     cmd_export_usage},
    {"info", cmd_info, "validate raw files and show what they hold",
     cmd_info_usage},
    {"params", cmd_params, "validate and list parameter files",
     cmd_params_usage},
    {"eval", cmd_eval, "evaluate a quantity of a parameter file",
     cmd_eval_usage},
    {"dsc", cmd_dsc, "glass transition and thermal events by DSC",
     cmd_dsc_usage},
    {"tma", cmd_tma, "thermal expansion below and above Tg by TMA",
     cmd_tma_usage},
    {"modulus", cmd_modulus, "Young's modulus of tensile specimens and E(T)",
     cmd_modulus_usage},
    {"ogden", cmd_ogden, "hyperelastic (Ogden) model of the silicone",
     cmd_ogden_usage},
    {"resistivity", cmd_resistivity,
     "resistivity versus temperature with hysteresis", cmd_resistivity_usage},
    {"joule", cmd_joule, "heat capacity and loss of Joule heating (Eq. 2)",
     cmd_joule_usage},
    {"predict", cmd_predict, "the actuator model: heating, bending, lock",
     cmd_predict_usage},
    {"diagnose", cmd_diagnose, "locate and explain model-recording mismatch",
     cmd_diagnose_usage},
    {"calibrate", cmd_calibrate, "the actuator's unknown constants from its recordings",
     cmd_calibrate_usage},
    {"strd", cmd_strd, "check the fitter on NIST StRD problems",
     cmd_strd_usage},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

const struct cli_command *cli_find(const char *name)
{
    for (size_t i = 0; name && i < NCOMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static void usage(FILE *fp)
{
    fprintf(fp,
            "Usage: matfit COMMAND [OPTIONS] FILES...\n"
            "Fit material parameters from raw test recordings (FORMATS.md "
            "v1),\nwrite parameter files, and predict a soft actuator.\n\n"
            "Commands:\n");
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(fp, "  %-12s %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "  %-12s %s\n", "help", "help on a command");
    fprintf(fp,
            "\nEvery command takes --json (machine output), -o FILE (written "
            "atomically),\n-q (no progress bar; one is drawn only on a terminal) and "
            "--help; '-' as\na file reads standard input. Exit status: 0 success, 1 bad "
            "input or failed\nfit, 2 bad usage.\n");
}

int main(int argc, char **argv)
{
    /* Numerics report errors by return code; GSL must never abort. */
    gsl_set_error_handler_off();
    /* A run allocates and frees many column-sized arrays: glibc would map
     * each one above 128 kB afresh and fault its pages in every time (an
     * eighth of a batch's time).  Kept in the heap instead, and the heap
     * not trimmed back between them: a short-lived process's choice. */
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    /* a file-size limit (ulimit -f) is a write error with its message and
     * the temporary files removed, not a kill that leaves them */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        usage(stdout);
        return CLI_OK;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        printf("matfit %s\n", mf_version());
        return CLI_OK;
    }
    if (strcmp(cmd, "help") == 0) {
        /* help takes a command's name and nothing else: an option (--json)
         * is refused, not ignored */
        for (int i = 2; i < argc; i++)
            if (argv[i][0] == '-' || i > 2)
                return cli_usage("help", "'%s': help takes a command's name only (matfit "
                                 "help COMMAND)", argv[i]);
        if (argc < 3) {
            usage(stdout);
            return CLI_OK;
        }
        const struct cli_command *c = cli_find(argv[2]);
        if (!c)
            return cli_usage("help", "unknown command '%s'", argv[2]);
        fputs(c->usage, stdout);
        return CLI_OK;
    }
    const struct cli_command *c = cli_find(cmd);
    if (!c) {
        fprintf(stderr, "matfit: unknown command '%s'\n", cmd);
        usage(stderr);
        return CLI_USAGE;
    }
    return c->run(argc - 1, argv + 1);
}
