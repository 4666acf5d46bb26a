/* matfit — the library's numbers never depend on the host's locale.
 *
 * A program that embeds the library (Python after
 * locale.setlocale(LC_NUMERIC, "de_DE.UTF-8"), a C++ GUI) may set a locale
 * whose decimal mark is a comma; the C library's printf and strtod family
 * then write "57,00" and stop at "0.5".  matfit formats numbers into
 * metadata, messages, reports and files and parses them again, so every
 * source of the library is compiled with this header forced in first
 * (-include core/clocale.h).  It only renames: the C library's own
 * declarations, included after it, then declare the wrappers of
 * core/clocale.c, which run each call in the "C" locale of the calling
 * thread (uselocale, POSIX 2008) and give the caller's back.  It includes
 * nothing, so a source's own feature-test macros still come first.  Not
 * installed; the command line never sets a locale.  (sscanf is not
 * renamed: glibc redirects it by an assembler name; the library parses
 * numbers with strtod.)
 */
#ifndef MATFIT_CLOCALE_H
#define MATFIT_CLOCALE_H

#define snprintf mf_c_snprintf
#define vsnprintf mf_c_vsnprintf
#define fprintf mf_c_fprintf
#define vfprintf mf_c_vfprintf
#define printf mf_c_printf
#define strtod mf_c_strtod

#endif
