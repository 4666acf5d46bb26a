#ifndef MATFIT_VERSION_H
#define MATFIT_VERSION_H

#ifdef __cplusplus
extern "C" {
#endif
#define MF_VERSION "0.1.0"
/* The library's version, a static string ("0.1.0"). */
const char *mf_version(void);
#ifdef __cplusplus
}
#endif

#endif
