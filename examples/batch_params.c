/* examples/batch_params.c — a filament batch's parameter file from C, with
 * the installed library alone (what `matfit batch --params-only DIR -o OUT`
 * writes, without the front end):
 *
 *     cc batch_params.c $(pkg-config --cflags --libs matfit) -o batch_params
 *     ./batch_params datasets/cpla-ref out/
 *
 * Exit 0 when every fit succeeded, 1 otherwise (what failed is printed). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <matfit/batch.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s DIR OUT/\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1], *out = argv[2];
    if (mkdir(out, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "%s: cannot create: %s\n", out, strerror(errno));
        return 1;
    }
    mf_error err = {0};
    mf_batch_files *files = NULL;
    if (mf_batch_discover(dir, out, NULL, NULL, 0, &files, &err) != MF_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    for (size_t i = 0; i < files->nproblems; i++)
        fprintf(stderr, "%s\n", files->problem[i]);
    /* the batch's name: the folder's, as the CLI takes it */
    const char *base = strrchr(dir, '/');
    base = base && base[1] ? base + 1 : dir;
    mf_batch_options o;
    mf_batch_options_default(&o);
    o.out = out;
    o.material = "CPLA";
    o.batch = base;
    o.json = 0; /* the text reports and the parameter file, as --params-only */
    mf_batch_result *r = NULL;
    int rc = mf_batch_run(files, &o, &r, &err);
    if (!r) {
        fprintf(stderr, "%s\n", err.msg);
        mf_batch_files_free(files);
        return 1;
    }
    for (size_t i = 0; i < r->njobs; i++) {
        const mf_batch_job *j = &r->job[i];
        for (size_t k = 0; j->set && k < j->set->n; k++)
            if (j->set->file[k].msg[0])
                fprintf(stderr, "%s\n", j->set->file[k].msg);
        if (j->set && j->set->msg[0])
            fprintf(stderr, "%s\n", j->set->msg);
        if (j->msg[0])
            fprintf(stderr, "%s\n", j->msg);
    }
    if (r->msg[0])
        fprintf(stderr, "%s\n", r->msg);
    printf("%s: %zu raw files; parameter file %s\n", dir, files->n,
           r->params_path[0] ? r->params_path : "(none)");
    mf_batch_result_free(r);
    mf_batch_files_free(files);
    return rc == MF_OK ? 0 : 1;
}
