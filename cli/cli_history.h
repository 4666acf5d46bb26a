/* The check command's history gate (cli/check_history.c). */
#ifndef MATFIT_CLI_HISTORY_H
#define MATFIT_CLI_HISTORY_H

#include "cli.h"

/* argv[first] against the archive at history with the rules of
 * rules_text (NULL: all); returns the exit status. */
int cli_check_history(int argc, char **argv, int first, const char *history,
                      const char *rules_text, const struct cli_common *c);

#endif
