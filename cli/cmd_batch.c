/* matfit batch DIR -o OUT/: a filament batch end to end. */
#define _XOPEN_SOURCE 700
#include "cli_read.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "matfit/batch.h"

const char cmd_batch_usage[] =
    "Usage: matfit batch [OPTIONS] DIR -o OUT/\n"
    "Run every fit on a batch's raw files (found by their 'test' key, in any\n"
    "sub-folder of DIR): DSC, TMA, resistivity, modulus, Ogden, Joule; write\n"
    "OUT/params.json and a text and JSON report per fit; run the actuator\n"
    "model on the new parameters (heating, bending, lock), the diagnosis of\n"
    "every Joule recording and of a bending recording against the actuator\n"
    "model (OUT/bending_diagnose.txt, .json); then the figures (gnuplot SVG, with their data\n"
    "and scripts in OUT/figures/) and OUT/report.html. A file that fails is\n"
    "reported and the rest still run; the exit status is then 1.\n"
    "\n"
    "  -o, --output OUT      the output folder (created)\n"
    "  --material M          (default: the files' 'material', else CPLA)\n"
    "  --batch B             (default: the folder's name)\n"
    "  --filler-fraction F   for the DSC crystallinity (default: each DSC file's\n"
    "                        filler_fraction metadata, else 0, said)\n"
    "  --no-report           skip figures and HTML (and the actuator model's\n"
    "                        95 % intervals, which only the figures' bands use)\n"
    "  --params-only         reading, every fit and the parameter file (with\n"
    "                        each fit's text report) and nothing else: no\n"
    "                        JSON reports, actuator model, diagnosis, figures\n"
    "  --png                 figures as PNG as well as SVG\n"
    "  --db DB               the report charts each quantity's lot history in\n"
    "                        archive DB with this lot marked (matfit trend)\n"
    "  --detection-limits    each diagnosis with its detection limits (the\n"
    "                        smallest effect of each mechanism the recording\n"
    "                        would show; about 0.2 s per recording)\n"
    "  --strict              a fit's warning (an implausible value, a lack of\n"
    "                        fit) fails it: exit 1, no parameter file\n"
    "  --follow-links        follow a symbolic link that leaves DIR (by default\n"
    "                        it is left out and said); a file reached twice\n"
    "                        (a link, a copy) is counted once either way\n"
    "  --json                the run's document on stdout (each job, file and\n"
    "                        diagnosis; an array for several materials)\n"
    "  --only-material M     only the files of material M (a folder of several\n"
    "                        materials runs once per material, into OUT/M/)\n"
    "Every file of DIR is read (a FORMATS.md file, or an instrument export\n"
    "with what it lacks in a sidecar FILE.meta beside it); *.meta, *.md,\n"
    "*.json and hidden files are not. The reading options below apply to\n"
    "every file:\n"
    CLI_READ_USAGE
    "  -q, --quiet           no progress bar (drawn on a terminal only)\n"
    "  -h, --help            this help\n";

int cmd_batch(int, char **);

struct batch_opts {
    const char *material, *batch, *filler, *only, *db;
    int no_report, png, params_only, limits, strict, follow_links;
};

static int bopt(int opt, const char *arg, void *ctx)
{
    struct batch_opts *b = ctx;
    switch (opt) {
    case 'M': b->material = arg; return CLI_OK;
    case 'B': b->batch = arg; return CLI_OK;
    case 'O': b->only = arg; return CLI_OK;
    case 'f': b->filler = arg; return CLI_OK;
    case 'n': b->no_report = 1; return CLI_OK;
    case 0x201: b->params_only = b->no_report = 1; return CLI_OK;
    case 'p': b->png = 1; return CLI_OK;
    case 0x202: b->db = arg; return CLI_OK;
    case 'L': b->limits = 1; return CLI_OK;
    case 'S': b->strict = 1; return CLI_OK;
    case 'F': b->follow_links = 1; return CLI_OK;
    default: {
        int h = cli_read_handle("batch", opt, arg);
        return h >= 0 ? h : CLI_USAGE;
    }
    }
}

/* What the library's run found, said: each job's files that failed, its
 * own failure; non-zero when anything failed. */
static int say_jobs(const mf_batch_result *r)
{
    for (size_t i = 0; i < r->njobs; i++) {
        const mf_batch_job *j = &r->job[i];
        if (j->set) {
            for (size_t k = 0; k < j->set->n; k++) {
                const mf_fitset_file *f = &j->set->file[k];
                if (f->skipped)
                    cli_msg("skipped: %s", f->msg);
                else if (!f->ok)
                    cli_msg("%s", f->msg);
            }
            if (j->set->msg[0])
                cli_msg("%s", j->set->msg);
            if (j->set->bad)
                cli_msg("batch: the %s fit failed (see above); the rest go on", j->kind->name);
        }
        if (j->msg[0])
            cli_msg("%s", j->msg);
    }
    for (size_t i = 0; i < r->ndiag; i++)
        if (r->diag[i].msg[0])
            cli_msg("%s", r->diag[i].msg);
    if (r->msg[0])
        cli_msg("%s", r->msg);
    if (r->actuator_note[0])
        cli_msg("note: %s", r->actuator_note);
    return r->bad;
}

/* One material's run, said: its jobs, the consistency note, where its
 * report is.  Non-zero when anything failed. */
static int say_run(const mf_batch_material_run *run, const char *dir, size_t nfiles,
                   size_t nruns, json_t *all)
{
    if (!run->result) {
        cli_msg("%s%s%s", nruns > 1 ? run->material : "", nruns > 1 ? ": " : "", run->msg);
        if (all)
            json_array_append_new(all, json_pack("{s:s, s:s, s:b, s:s}", "material",
                                                 run->material, "out", run->out, "ok", 0,
                                                 "message", run->msg));
        return 1;
    }
    const mf_batch_result *r = run->result;
    int bad = say_jobs(r);
    if (all) {
        /* --json: the library's document of the run, its material and folder */
        json_t *d = mf_batch_result_json(r);
        if (d) {
            json_object_set_new(d, "material", json_string(run->material));
            json_object_set_new(d, "out", json_string(run->out));
            json_object_set_new(d, "report_html", r->report_written ? json_string("report.html")
                                                                    : json_null());
            json_array_append_new(all, d);
        }
        return bad;
    }
    if (r->disagree)
        cli_msg("note: %zu pair%s of the batch's tests disagree (matfit check --consistency "
                "%s says which)", r->disagree, r->disagree == 1 ? "" : "s", r->params_path);
    if (r->report_msg[0])
        cli_msg("%s", r->report_msg);
    if (r->history_msg[0])
        cli_msg("the lot history: %s", r->history_msg);
    printf("matfit batch: %zu raw files from %s%s%s; parameter file %s%s%s\n", nfiles, dir,
           nruns > 1 ? ", material " : "", nruns > 1 ? run->material : "",
           r->params_path[0] ? r->params_path : "(none)", r->report_written ? "; report " : "",
           r->report_written ? run->out : "");
    if (r->report_written)
        printf("matfit batch: open %s/report.html\n", run->out);
    return bad;
}

int cmd_batch(int argc, char **argv)
{
    static const struct option extra[] = {
        {"material", required_argument, NULL, 'M'},
        {"batch", required_argument, NULL, 'B'},
        {"filler-fraction", required_argument, NULL, 'f'},
        {"no-report", no_argument, NULL, 'n'},
        {"params-only", no_argument, NULL, 0x201},
        {"png", no_argument, NULL, 'p'},
        {"db", required_argument, NULL, 0x202},
        {"detection-limits", no_argument, NULL, 'L'},
        {"strict", no_argument, NULL, 'S'},
        {"follow-links", no_argument, NULL, 'F'},
        {"only-material", required_argument, NULL, 'O'},
        CLI_READ_LONGOPTS,
        {0, 0, 0, 0}};
    struct batch_opts bo = {.filler = NULL};
    struct cli_common c;
    int first;
    int rc = cli_parse("batch", argc, argv, extra, &c, bopt, &bo, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first != argc - 1)
        return cli_usage("batch", "expected one folder DIR");
    if (!c.output)
        return cli_usage("batch", "-o OUT/ (the output folder) is required");
    const char *dir = argv[first], *out = c.output;
    /* "out/" given: out/params.json said, never out//params.json */
    static char outbuf[4096];
    snprintf(outbuf, sizeof outbuf, "%s", out);
    for (size_t l = strlen(outbuf); l > 1 && outbuf[l - 1] == '/';)
        outbuf[--l] = '\0';
    out = outbuf;
    char *end;
    double ff = bo.filler ? strtod(bo.filler, &end) : 0;
    if (bo.filler && (end == bo.filler || *end || !(ff >= 0 && ff < 1)))
        return cli_usage("batch", "--filler-fraction must be in [0, 1)");
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        cli_msg("%s: not a folder", dir);
        return CLI_INPUT;
    }
    if (mkdir(out, 0755) != 0 && errno != EEXIST) {
        cli_msg("%s: cannot create: %s", out, strerror(errno));
        return CLI_INPUT;
    }
    mf_batch_files *files = NULL;
    mf_error err = {0};
    if (mf_batch_discover(dir, out, NULL, &cli_read_global.o,
                          bo.follow_links ? MF_BATCH_FOLLOW_LINKS : 0, &files, &err) != MF_OK)
        return cli_fail(&err);
    int bad = files->nproblems > 0;
    for (size_t i = 0; i < files->nproblems; i++)
        cli_msg("%s", files->problem[i]);
    for (size_t i = 0; i < files->nnotes; i++)
        cli_msg("note: %s", files->note[i]);
    if (!files->n) {
        cli_msg("%s: no raw files (FORMATS.md) found", dir);
        mf_batch_files_free(files);
        return CLI_INPUT;
    }
    /* Several materials are never pooled: the library runs each into its
     * own folder OUT/<material>/ with its own parameter file. */
    const char *base = strrchr(dir, '/');
    base = base && base[1] ? base + 1 : dir;
    mf_batch_options o;
    mf_batch_options_default(&o);
    o.out = out;
    o.material = bo.material;
    o.batch = bo.batch ? bo.batch : base;
    o.only = bo.only;
    o.filler_fraction = bo.filler ? ff : NAN;
    o.read = &cli_read_global.o;
    o.json = !bo.params_only;
    o.diagnose = o.actuator = !bo.params_only;
    o.detection_limits = bo.limits;
    o.strict = bo.strict;
    /* the predictions' intervals are for the report's bands: --no-report
     * keeps its time */
    o.intervals = !bo.no_report;
    o.report = !bo.no_report;
    o.png = bo.png;
    o.db = bo.db;
    /* a bar on a terminal as the units finish (-q: none) */
    o.progress = cli_progress;
    mf_batch_runs *runs = NULL;
    if (mf_batch_run_materials(files, &o, &runs, &err) != MF_OK && !runs) {
        mf_batch_files_free(files);
        return cli_fail(&err); /* it could not start: out of memory, --only-material */
    }
    if (runs->n > 1)
        cli_msg("batch: %zu materials (%s, %s%s): one run and parameter file each", runs->n,
                runs->run[0].material, runs->run[1].material, runs->n > 2 ? ", ..." : "");
    rc = CLI_OK;
    json_t *all = c.json ? json_array() : NULL;
    for (size_t k = 0; k < runs->n; k++)
        if (say_run(&runs->run[k], dir, files->n, runs->n, all))
            rc = CLI_INPUT;
    /* --json: one document, or an array for several materials */
    if (all && cli_json(stdout, runs->n == 1 ? json_incref(json_array_get(all, 0)) : json_incref(all)) != CLI_OK)
        rc = CLI_INPUT;
    json_decref(all);
    mf_batch_runs_free(runs);
    mf_batch_files_free(files);
    return bad ? CLI_INPUT : rc;
}
