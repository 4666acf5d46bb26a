/* matfit batch DIR -o OUT/: a filament batch end to end. */
#define _XOPEN_SOURCE 700
#include "cli.h"

#include <errno.h>
#include <signal.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "report_html.h"

const char cmd_batch_usage[] =
    "Usage: matfit batch [OPTIONS] DIR -o OUT/\n"
    "Run every fit on a batch's raw files (found by their 'test' key, in any\n"
    "sub-folder of DIR): DSC, TMA, resistivity, modulus, Ogden, Joule; write\n"
    "OUT/params.json and a text and JSON report per fit; run the actuator\n"
    "model on the new parameters (heating, bending, lock) and the diagnosis on\n"
    "every Joule recording; then the figures (gnuplot SVG, with their data\n"
    "and scripts in OUT/figures/) and OUT/report.html. A file that fails is\n"
    "reported and the rest still run; the exit status is then 1.\n"
    "\n"
    "  -o, --output OUT      the output folder (created)\n"
    "  --material M          (default: the files' 'material', else CPLA)\n"
    "  --batch B             (default: the folder's name)\n"
    "  --filler-fraction F   for the DSC crystallinity (default 0.2, CPLA)\n"
    "  --no-report           skip figures and HTML\n"
    "  --params-only         reading, every fit and the parameter file (with\n"
    "                        each fit's text report) and nothing else: no\n"
    "                        JSON reports, actuator model, diagnosis, figures\n"
    "  --png                 figures as PNG as well as SVG\n"
    "  --only-material M     only the files of material M (a folder of several\n"
    "                        materials runs once per material, into OUT/M/)\n"
    "Every file of DIR is read (a FORMATS.md file, or an instrument export\n"
    "with what it lacks in a sidecar FILE.meta beside it); *.meta, *.md,\n"
    "*.json and hidden files are not. The reading options below apply to\n"
    "every file:\n"
    CLI_READ_USAGE
    "  -h, --help            this help\n";

int cmd_dsc(int, char **);
int cmd_tma(int, char **);
int cmd_resistivity(int, char **);
int cmd_modulus(int, char **);
int cmd_ogden(int, char **);
int cmd_joule(int, char **);
int cmd_predict(int, char **);
int cmd_diagnose(int, char **);
int cmd_batch(int, char **);

#define MAXFILES 4096

static struct {
    char *path[MAXFILES];
    char kind[MAXFILES][16];
    char material[MAXFILES][64]; /* the file's 'material', "" when none */
    size_t n;
    int bad;
} found;

/* Every file of the folder is a raw file (a FORMATS.md file or an export,
 * whatever its name) except a sidecar (FILE.meta), a hidden file, and the
 * documents and outputs that sit beside data (README.md, *.json, figures). */
static int raw_candidate(const char *path)
{
    static const char *const skip[] = {".meta", ".md", ".json", ".html", ".svg",
                                       ".png", ".pdf", ".gp", ".pc", NULL};
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (base[0] == '.')
        return 0;
    size_t l = strlen(base);
    for (const char *const *e = skip; *e; e++) {
        size_t el = strlen(*e);
        if (l > el && strcmp(base + l - el, *e) == 0)
            return 0;
    }
    return 1;
}

/* The output folder, resolved, when it lies inside the batch's folder: its
 * reports are not raw files. */
static char out_real[4096], parent_out_real[4096];

/* Non-zero when the resolved path lies inside the folder root ("" never). */
static int inside(const char *path, const char *root)
{
    size_t l = strlen(root);
    return l && strncmp(path, root, l) == 0 && path[l] == '/';
}

static int visit(const char *path, const struct stat *st, int flag,
                 struct FTW *f)
{
    (void)st;
    (void)f;
    if (flag == FTW_DNR || flag == FTW_NS) {
        /* a folder that cannot be read, a file that cannot be examined:
         * named, and the batch's exit status says so */
        cli_msg("skipped: %s: cannot read: %s", path, strerror(errno ? errno : EACCES));
        found.bad = 1;
        return 0;
    }
    if (flag == FTW_SLN) {
        cli_msg("skipped: %s: a symbolic link to nothing", path);
        found.bad = 1;
        return 0;
    }
    if (flag != FTW_F || !raw_candidate(path))
        return 0;
    /* not the outputs: this run's, and in a per-material run the whole
     * batch's */
    char rp[4096];
    if ((out_real[0] || parent_out_real[0]) && realpath(path, rp) &&
        (inside(rp, out_real) || inside(rp, parent_out_real)))
        return 0;
    if (found.n >= MAXFILES) {
        /* a named limit, never a silent truncation */
        cli_msg("%s: more than %d raw files in one batch (the limit); run the batch on "
                "sub-folders", path, MAXFILES);
        found.bad = 1;
        return 1;
    }
    /* what the file is, from its metadata and header; the fit that takes
     * it reads the rows, and leaves it out if they are bad */
    mf_error err = {0};
    mf_dataset *ds = NULL;
    if (cli_open(path, MF_READ_HEAD, &ds, &err) != MF_OK) {
        cli_msg("skipped: %s", err.msg);
        found.bad = 1;
        return 0;
    }
    found.path[found.n] = strdup(path);
    if (!found.path[found.n]) {
        cli_msg("batch: out of memory");
        mf_dataset_free(ds);
        found.bad = 1;
        return 1; /* stop the walk */
    }
    snprintf(found.kind[found.n], sizeof found.kind[0], "%s", mf_dataset_kind(ds));
    const char *m = mf_dataset_meta_string(ds, "material");
    snprintf(found.material[found.n], sizeof found.material[0], "%s", m ? m : "");
    found.n++;
    mf_dataset_free(ds);
    return 0;
}

struct batch_opts {
    const char *material, *batch, *filler, *only;
    int no_report, png, params_only;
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
    case 'q': b->params_only = b->no_report = 1; return CLI_OK;
    case 'p': b->png = 1; return CLI_OK;
    default: {
        int h = cli_read_handle("batch", opt, arg);
        return h >= 0 ? h : CLI_USAGE;
    }
    }
}

static int cmp_path(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Runs cmd with fixed arguments and the files of one kind. */
static int run_kind(int (*cmd)(int, char **), const char *name, const char *kind,
                    const char *out, const char *const *fixed, size_t nfixed, int json)
{
    /* the reading options passed on: two words each */
    size_t nread = 2 * (cli_read_global.o.nmeta + cli_read_global.o.nmap) + 12;
    char **argv = calloc(nfixed + found.n + 8 + nread, sizeof *argv);
    char txt[4200], js[4200];
    snprintf(txt, sizeof txt, "%s/%s.txt", out, name);
    snprintf(js, sizeof js, "%s/%s.json", out, name);
    int argc = 0;
    argv[argc++] = (char *)name;
    argv[argc++] = "-o";
    argv[argc++] = txt;
    if (json) {
        argv[argc++] = "--json-out";
        argv[argc++] = js;
    }
    argv[argc++] = "--skip-unreadable";
    cli_read_argv(&cli_read_global, argv, &argc, argc + (int)nread);
    for (size_t i = 0; i < nfixed; i++)
        argv[argc++] = (char *)fixed[i];
    size_t nf = 0;
    for (size_t i = 0; i < found.n; i++)
        if (strcmp(found.kind[i], kind) == 0) {
            argv[argc++] = found.path[i];
            nf++;
        }
    int rc = CLI_OK;
    if (nf) {
        rc = cmd(argc, argv);
        if (rc != CLI_OK)
            cli_msg("batch: the %s fit failed (see above); the rest go on", name);
    }
    free(argv);
    return nf ? rc : -1;
}

static void progress(int k, int total, const char *what)
{
    if (isatty(STDERR_FILENO)) {
        int w = 30, done = w * k / total;
        fprintf(stderr, "\r[%.*s%*s] %d/%d %-24s", done,
                "##############################", w - done, "", k, total, what);
        if (k == total)
            fputc('\n', stderr);
    } else {
        fprintf(stderr, "matfit batch: [%d/%d] %s\n", k, total, what);
    }
}

/* One byte down a dependency's pipe, once: its write end *wfd is then
 * closed. */
static void signal_done(int *wfd)
{
    if (*wfd < 0)
        return;
    if (write(*wfd, "d", 1) < 0) {
        /* nobody waits any more */
    }
    close(*wfd);
    *wfd = -1;
}

/* Waits on the read end rfd for that byte, or for the writer's end (EOF:
 * at once once the byte has been taken, for the writer closed it). */
static void wait_done(int rfd)
{
    char c;
    if (rfd >= 0)
        while (read(rfd, &c, 1) < 0 && errno == EINTR)
            ;
}

/* The read end of the batch's DSC-done pipe, for the modulus's wait. */
static int batch_dsc_fd = -1;
static void wait_dsc(void) { wait_done(batch_dsc_fd); }

/* The diagnosis of every Joule recording, text and JSON; non-zero on
 * failure. */
static int run_diagnosis(const char *out)
{
    char dj[4200], dt[4200];
    snprintf(dj, sizeof dj, "%s/diagnose.json", out);
    snprintf(dt, sizeof dt, "%s/diagnose.txt", out);
    char **a = calloc(found.n + 6, sizeof *a);
    if (!a)
        return 1;
    int n = 0;
    a[n++] = "diagnose";
    a[n++] = "-o";
    a[n++] = dt;
    a[n++] = "--json-out";
    a[n++] = dj;
    for (size_t i = 0; i < found.n; i++)
        if (strcmp(found.kind[i], "joule") == 0)
            a[n++] = found.path[i];
    int bad = n > 5 && cmd_diagnose(n, a) != CLI_OK;
    free(a);
    return bad;
}

/* The actuator model on the new parameters (heating, bending, lock) and
 * the comparison with a bending recording; non-zero on failure. */
static int run_actuator(const char *out, char *params)
{
    if (access(params, F_OK) != 0)
        return 0;
    char p1[4200], p2[4200], p3[4200];
    snprintf(p1, sizeof p1, "%s/heating.json", out);
    snprintf(p2, sizeof p2, "%s/bending.json", out);
    snprintf(p3, sizeof p3, "%s/lock.json", out);
    char *h[] = {"predict", "heating", "--params", params, "--json", "-o", p1};
    /* with nothing heated too: the straight actuator under pressure */
    char *b[] = {"predict", "bending", "--params", params, "--active", "none,1,2,3,123",
                 "--json", "-o", p2};
    char *l[] = {"predict", "lock", "--params", params, "--json", "-o", p3};
    int r1 = cmd_predict(7, h), r2 = cmd_predict(9, b), r3 = cmd_predict(7, l);
    if (r1 || r2 || r3)
        cli_msg("batch: the actuator model needs E and resistivity; not run "
                "in full");
    for (size_t i = 0; !r2 && i < found.n; i++)
        if (strcmp(found.kind[i], "bending") == 0) {
            char p4[4200];
            snprintf(p4, sizeof p4, "%s/bending_compare.txt", out);
            char *cmp[] = {"predict", "bending", "--params", params, "--compare",
                           found.path[i], "-o", p4};
            return cmd_predict(8, cmp) != CLI_OK;
        }
    return 0;
}

/* The kinds whose recordings every material's run takes. */
static int shared_kind(const char *kind)
{
    return strcmp(kind, "uniaxial") == 0 || strcmp(kind, "bending") == 0;
}

/* A folder of several materials: the batch once per material, into
 * OUT/<material>/, with the caller's options. */
static int batch_materials(int argc, char **argv, int first, const struct batch_opts *bo,
                           const char *out, char mats[][64], size_t nm)
{
    int rc = CLI_OK;
    for (size_t i = 0; i < found.n; i++)
        free(found.path[i]);
    cli_msg("batch: %zu materials (%s%s%s%s): one run and parameter file each", nm, mats[0],
            nm > 1 ? ", " : "", nm > 1 ? mats[1] : "", nm > 2 ? ", ..." : "");
    if (!realpath(out, parent_out_real))
        parent_out_real[0] = '\0';
    for (size_t k = 0; k < nm; k++) {
        char sub[4300];
        /* a folder name from the material: no path separators */
        char safe[64];
        snprintf(safe, sizeof safe, "%s", mats[k]);
        for (char *p = safe; *p; p++)
            if (*p == '/' || *p == ' ')
                *p = '_';
        snprintf(sub, sizeof sub, "%s/%s", out, safe);
        /* the caller's arguments, then the material's: the last -o and
         * --material win in getopt's order */
        char **av = calloc((size_t)argc + 8, sizeof *av);
        if (!av)
            return CLI_INPUT;
        int ac = 0;
        for (int a = 0; a < first; a++)
            av[ac++] = argv[a];
        av[ac++] = "--only-material";
        av[ac++] = mats[k];
        av[ac++] = "-o";
        av[ac++] = sub;
        for (int a = first; a < argc; a++)
            av[ac++] = argv[a];
        (void)bo;
        int r = cmd_batch(ac, av);
        free(av);
        if (r != CLI_OK)
            rc = r;
    }
    parent_out_real[0] = '\0';
    return rc;
}

int cmd_batch(int argc, char **argv)
{
    static const struct option extra[] = {
        {"material", required_argument, NULL, 'M'},
        {"batch", required_argument, NULL, 'B'},
        {"filler-fraction", required_argument, NULL, 'f'},
        {"no-report", no_argument, NULL, 'n'},
        {"params-only", no_argument, NULL, 'q'},
        {"png", no_argument, NULL, 'p'},
        {"only-material", required_argument, NULL, 'O'},
        CLI_READ_LONGOPTS,
        {0, 0, 0, 0}};
    struct batch_opts bo = {.filler = "0.2"};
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
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        cli_msg("%s: not a folder", dir);
        return CLI_INPUT;
    }
    if (mkdir(out, 0755) != 0 && errno != EEXIST) {
        cli_msg("%s: cannot create: %s", out, strerror(errno));
        return CLI_INPUT;
    }
    memset(&found, 0, sizeof found);
    if (!realpath(out, out_real))
        out_real[0] = '\0';
    nftw(dir, visit, 16, 0); /* symlinks followed (glibc visits each object once) */
    /* a stable order, whatever the file system returns */
    char *tmpk[MAXFILES];
    for (size_t i = 0; i < found.n; i++) {
        size_t l = strlen(found.path[i]) + strlen(found.material[i]);
        tmpk[i] = malloc(l + 24);
        if (!tmpk[i]) {
            for (size_t k = 0; k < i; k++)
                free(tmpk[k]);
            for (size_t k = i; k < found.n; k++)
                free(found.path[k]);
            cli_msg("batch: out of memory");
            return CLI_INPUT;
        }
        snprintf(tmpk[i], l + 24, "%s\t%s\t%s", found.path[i], found.kind[i],
                 found.material[i]);
        free(found.path[i]);
    }
    qsort(tmpk, found.n, sizeof *tmpk, cmp_path);
    for (size_t i = 0; i < found.n; i++) {
        char *tab = strchr(tmpk[i], '\t'), *tab2 = strchr(tab + 1, '\t');
        *tab = *tab2 = '\0';
        found.path[i] = tmpk[i];
        snprintf(found.kind[i], sizeof found.kind[0], "%s", tab + 1);
        snprintf(found.material[i], sizeof found.material[0], "%s", tab2 + 1);
    }
    if (!found.n) {
        cli_msg("%s: no raw files (FORMATS.md) found", dir);
        return CLI_INPUT;
    }
    /* Several materials are never pooled: each gets its own run, its own
     * folder OUT/<material>/ and parameter file (a file without a
     * 'material' belongs to the batch's --material, CPLA by default).  The
     * silicone's (uniaxial) and the actuator's (bending) recordings belong
     * to every run: they are the actuator's, whatever its hinges are. */
    const char *dflt = bo.material ? bo.material : "CPLA";
    if (bo.only) {
        size_t k = 0;
        for (size_t i = 0; i < found.n; i++) {
            const char *m = found.material[i][0] ? found.material[i] : dflt;
            if (strcmp(m, bo.only) == 0 || shared_kind(found.kind[i])) {
                found.path[k] = found.path[i];
                memcpy(found.kind[k], found.kind[i], sizeof found.kind[0]);
                memcpy(found.material[k], found.material[i], sizeof found.material[0]);
                k++;
            } else {
                free(found.path[i]);
            }
        }
        found.n = k;
        if (!k) {
            cli_msg("%s: no raw files of material '%s'", dir, bo.only);
            return CLI_INPUT;
        }
    } else {
        char mats[16][64];
        size_t nm = 0;
        int too_many = 0;
        for (size_t i = 0; i < found.n; i++) {
            const char *m = found.material[i][0] ? found.material[i] : dflt;
            if (shared_kind(found.kind[i]))
                continue;
            size_t j = 0;
            while (j < nm && strcmp(mats[j], m) != 0)
                j++;
            if (j == nm && nm < 16)
                snprintf(mats[nm++], sizeof mats[0], "%s", m);
            else if (j == nm)
                too_many = 1;
        }
        if (too_many) {
            cli_msg("%s: more than 16 materials in one folder; run 'matfit batch "
                    "--only-material M' for each", dir);
            return CLI_INPUT;
        }
        if (nm > 1)
            return batch_materials(argc, argv, first, &bo, out, mats, nm);
    }
    /* The fits write a working parameter file; it replaces OUT/params.json
     * by one rename when they are all done, so a batch killed at any
     * moment leaves the previous params.json whole (and a stray working
     * file), never a partial or missing one. */
    char params[4200], final_params[4200];
    snprintf(params, sizeof params, "%s/.params.json.partial", out);
    snprintf(final_params, sizeof final_params, "%s/params.json", out);
    unlink(params); /* a batch starts its parameter file afresh */
    const char *base = strrchr(dir, '/');
    base = base && base[1] ? base + 1 : dir;
    /* the parameter file's material: the one this run is for */
    const char *mat = bo.only ? bo.only : dflt;
    const char *bat = bo.batch ? bo.batch : base;
    const char *wp[] = {"--write-params", params, "--material", mat, "--batch", bat};
    const char *dscx[] = {"--write-params", params, "--material", mat, "--batch", bat,
                          "--filler-fraction", bo.filler};
    const char *modx[] = {"--write-params", params, "--params-if-present", params,
                          "--material", mat, "--batch", bat};
    int bad = found.bad, step = 0, total = bo.params_only ? 6 : bo.no_report ? 8 : 9;
    /* The jobs, in the order each process takes its own.  They run in two
     * processes, one per core; each fit adds its quantities to the
     * parameter file under the file's lock (cli_params_lock).  Two
     * dependencies are pipes the child writes a byte to: DSC done (the
     * modulus takes Tg from it, for E(Tg)/E(room), and waits for it
     * through cli_params_wait only after fitting its specimens), and the
     * child's fits done (the actuator model needs every quantity); a
     * reader also gets EOF when the child ends.  So the diagnosis, which
     * needs no parameters, runs beside the actuator model. */
    enum { FIT, DIAGNOSE, ACTUATOR };
    struct {
        int type;
        int (*cmd)(int, char **);
        const char *name, *kind;
        const char *const *fx;
        size_t nfx;
        int child; /* 1: the child's, 0: here */
    } jobs[] = {
        {FIT, cmd_dsc, "dsc", "dsc", dscx, 8, 1},
        /* the modulus first: it waits for DSC's Tg only after its
         * specimens (cli_params_wait) */
        {FIT, cmd_modulus, "modulus", "tensile", modx, 8, 0},
        {FIT, cmd_joule, "joule", "joule", wp, 6, 0},
        {FIT, cmd_tma, "tma", "tma", wp, 6, 1},
        {FIT, cmd_resistivity, "resistivity", "resistance", wp, 6, 0},
        {FIT, cmd_ogden, "ogden", "uniaxial", wp, 6, 1},
        {DIAGNOSE, cmd_diagnose, "diagnosis", "joule", NULL, 0, 1},
        {ACTUATOR, cmd_predict, "actuator model", NULL, NULL, 0, 0},
    };
    size_t njobs = bo.params_only ? 6 : sizeof jobs / sizeof jobs[0];
    /* without both pipes the dependencies could not be kept: no child then,
     * the jobs run in turn (a failed pipe() leaves its pair at −1) */
    int dsc_done[2] = {-1, -1}, fits_done[2] = {-1, -1};
    int piped = pipe(dsc_done) == 0 && pipe(fits_done) == 0;
    fflush(stdout);
    fflush(stderr);
    pid_t child = piped ? fork() : -1;
    if (child < 0)
        cli_msg("batch: cannot start a second process (%s); the jobs run in "
                "turn", strerror(errno));
    if (child == 0) {
        signal(SIGPIPE, SIG_IGN); /* a byte nobody reads is no error */
        /* the child's work dies with its parent (kill -9 of the batch) */
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() == 1)
            _exit(1);
    }
    /* each side keeps its end of the pipes; without a child, none */
    for (int q = 0; q < 2; q++) {
        int *pp = q ? fits_done : dsc_done;
        if (child != 0 && pp[1] >= 0) {
            close(pp[1]);
            pp[1] = -1;
        }
        if (child <= 0 && pp[0] >= 0) {
            close(pp[0]);
            pp[0] = -1;
        }
    }
    if (child > 0) {
        batch_dsc_fd = dsc_done[0];
        cli_params_wait = wait_dsc;
    }
    for (size_t k = 0; k < njobs; k++) {
        /* no child: every job here; else each its own */
        if (child >= 0 && jobs[k].child != (child == 0))
            continue;
        if (child == 0 && jobs[k].type != FIT)
            signal_done(&fits_done[1]); /* the child's fits are all before */
        if (jobs[k].type == ACTUATOR)
            wait_done(fits_done[0]);
        progress((int)k + 1, total, jobs[k].name);
        int r = 0;
        if (jobs[k].type == FIT)
            r = run_kind(jobs[k].cmd, jobs[k].name, jobs[k].kind, out, jobs[k].fx,
                         jobs[k].nfx, !bo.params_only) > 0;
        else if (jobs[k].type == DIAGNOSE)
            r = run_diagnosis(out);
        else
            r = run_actuator(out, params);
        if (r)
            bad = 1;
        if (jobs[k].cmd == cmd_dsc && child == 0)
            signal_done(&dsc_done[1]);
    }
    step = (int)njobs;
    if (child == 0) {
        signal_done(&fits_done[1]);
        fflush(stdout);
        fflush(stderr);
        _exit(bad ? 1 : 0);
    }
    cli_params_wait = NULL;
    if (child > 0) {
        int st = 0;
        while (waitpid(child, &st, 0) < 0 && errno == EINTR)
            ;
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
            bad = 1;
    }
    /* the read ends stay open until the child has gone: its last byte
     * must not meet a closed pipe */
    for (int q = 0; q < 2; q++) {
        int *pp = q ? fits_done : dsc_done;
        if (pp[0] >= 0)
            close(pp[0]);
    }
    /* the parameter file, whole, in one rename; none written is said (and
     * an older one does not stand for this run) */
    int have_params = access(params, F_OK) == 0;
    if (have_params && rename(params, final_params) != 0) {
        cli_msg("%s: cannot write: %s", final_params, strerror(errno));
        bad = 1;
        have_params = 0;
    } else if (!have_params) {
        unlink(final_params);
        cli_msg("batch: no quantity could be fitted: no parameter file written");
        bad = 1;
    }
    if (!bo.no_report) {
        progress(++step, total, "figures and report");
        mf_error err = {0};
        const char *paths[MAXFILES];
        const char *kinds[MAXFILES];
        for (size_t i = 0; i < found.n; i++) {
            paths[i] = found.path[i];
            kinds[i] = found.kind[i];
        }
        if (mf_html_report(out, paths, kinds, found.n, bo.png, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
        }
    }
    for (size_t i = 0; i < found.n; i++)
        free(found.path[i]);
    printf("matfit batch: %zu raw files from %s; parameter file %s%s%s\n", found.n, dir,
           have_params ? final_params : "(none)", bo.no_report ? "" : "; report ",
           bo.no_report ? "" : out);
    if (!bo.no_report)
        printf("matfit batch: open %s/report.html\n", out);
    return bad ? CLI_INPUT : CLI_OK;
}

