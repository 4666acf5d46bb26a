/* A progress bar on a terminal for long work (mf_progress_fn): drawn on
 * standard error only when it is a terminal and -q was not given, cleared
 * before any message so that a note never runs into it. */
#include "cli.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

int cli_quiet;

static int drawn;      /* a bar is on the line */
static int last = -1;  /* the percentage last drawn */

void cli_progress_clear(void)
{
    if (drawn) {
        fputs("\r\033[K", stderr);
        drawn = 0;
    }
}

void cli_progress(void *ctx, size_t done, size_t total, const char *what)
{
    (void)ctx;
    if (cli_quiet || !total || !isatty(STDERR_FILENO))
        return;
    if (done >= total) {
        cli_progress_clear();
        last = -1;
        return;
    }
    int pc = (int)(100.0 * (double)done / (double)total);
    if (pc == last && drawn)
        return; /* nothing new to show */
    last = pc;
    int w = 30, full = w * pc / 100;
    fprintf(stderr, "\r\033[K[%.*s%*s] %3d%% %s", full, "##############################",
            w - full, "", pc, what ? what : "");
    fflush(stderr);
    drawn = 1;
}
