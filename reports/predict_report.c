/* A prediction's text and CSV (matfit predict's), from its document alone
 * (pipeline/predict.c's mf_predict_json, with its "setting"): what a C,
 * C++ or Python caller renders is the CLI's. */
#include "matfit/report_actuator.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/memtext.h"

/* A number of the setting (NAN when absent), and element i of one of its
 * arrays. */
#define SNUM(s, key)                                                                       \
    (json_is_number(json_object_get(s, key)) ? json_number_value(json_object_get(s, key)) \
                                             : NAN)
#define SAT(s, key, i) json_number_value(json_array_get(json_object_get(s, key), i))

/* " +/- h" (half the 95 % interval the library put beside key), or "". */
static const char *pm(const json_t *obj, const char *key, size_t i, char *buf, size_t n)
{
    char k[64];
    snprintf(k, sizeof k, "%s_ci95", key);
    json_t *ci = json_object_get(obj, k);
    if (json_is_array(ci) && json_is_array(json_array_get(ci, 0)))
        ci = json_array_get(ci, i); /* one pair per joint */
    buf[0] = '\0';
    if (json_is_array(ci) && json_array_size(ci) == 2)
        snprintf(buf, n, " +/- %.2g", 0.5 * (json_number_value(json_array_get(ci, 1)) -
                                            json_number_value(json_array_get(ci, 0))));
    return buf;
}

/* A history as CSV: a column per series, and beside each that carries
 * its interval (<key>_ci95, one pair per step) its bounds, <key>_lo and
 * <key>_hi (empty where undefined). */
static void csv_history(FILE *fp, const json_t *d, const char *const *cols, size_t nc)
{
    json_t *ci[8 + MF_HINGES_MAX];
    assert(nc <= sizeof ci / sizeof ci[0]);
    size_t n = json_array_size(json_object_get(d, cols[0]));
    for (size_t c = 0; c < nc; c++) {
        char k[64];
        snprintf(k, sizeof k, "%s_ci95", cols[c]);
        ci[c] = json_object_get(d, k);
        fprintf(fp, "%s%s", c ? "," : "", cols[c]);
        if (json_is_array(ci[c]))
            fprintf(fp, ",%s_lo,%s_hi", cols[c], cols[c]);
    }
    fputc('\n', fp);
    for (size_t k = 0; k < n; k++)
        for (size_t c = 0; c < nc; c++) {
            fprintf(fp, "%s%.6g", c ? "," : "",
                    json_number_value(json_array_get(json_object_get(d, cols[c]), k)));
            if (json_is_array(ci[c])) {
                json_t *pr = json_array_get(ci[c], k);
                if (json_array_size(pr) == 2)
                    fprintf(fp, ",%.6g,%.6g", json_number_value(json_array_get(pr, 0)),
                            json_number_value(json_array_get(pr, 1)));
                else
                    fputs(",,", fp);
            }
            if (c + 1 == nc)
                fputc('\n', fp);
        }
}

/* The heating history or the thickness sweep, as text or CSV, from the
 * library's document.
 * Inputs:  d the heating document; fp the stream; csv 1 for CSV
 * Returns: nothing (the caller checks fp's error state). */
static void heating_text(const json_t *d, FILE *fp, int csv)
{
    size_t k;
    json_t *row;
    const json_t *s = json_object_get(d, "setting");
    double tg_C = SNUM(s, "tg_C"), ambient_C = SNUM(s, "ambient_C");
    if (json_object_get(d, "sweep")) {
        if (csv)
            fprintf(fp, "thickness_mm,cooling_time_s\n");
        else
            fprintf(fp, "Cooling from Tg = %.1f degC to %.1f degC (+1 K), bare %gx%g mm "
                        "sample:\n",
                    tg_C, ambient_C + 1, SAT(s, "sample_mm", 0), SAT(s, "sample_mm", 1));
        json_array_foreach(json_object_get(d, "rows"), k, row)
        {
            double t = json_number_value(json_object_get(row, "thickness_mm"));
            json_t *ct = json_object_get(row, "cooling_time_s");
            double c = json_is_number(ct) ? json_number_value(ct) : NAN;
            char b[48];
            if (csv)
                fprintf(fp, "%g,%.4g\n", t, c);
            else
                fprintf(fp, "    thickness %5.2f mm: %7.1f s%s\n", t, c,
                        pm(row, "cooling_time_s", 0, b, sizeof b));
        }
        return;
    }
#define NUM(key) (json_is_number(json_object_get(d, key)) ? json_number_value(json_object_get(d, key)) : NAN)
    if (csv) {
        static const char *const cols[] = {"time_s", "temperature_C", "silicone_C",
                                           "current_A"};
        csv_history(fp, d, cols, sizeof cols / sizeof cols[0]);
        return;
    }
    int volt = strcmp(json_string_value(json_object_get(s, "drive")), "voltage") == 0;
    int encapsulated = json_is_true(json_object_get(s, "encapsulated"));
    fprintf(fp, "Hinge heating (%s, %gx%gx%g mm), %s %g %s for %g s, ambient %g degC\n",
            encapsulated ? "encapsulated in silicone" : "bare sample", SAT(s, "hinge_mm", 0),
            SAT(s, "hinge_mm", 1), SAT(s, "hinge_mm", 2),
            volt ? "constant voltage" : "constant current", SNUM(s, "drive_value"),
            volt ? "V" : "A", SNUM(s, "on_s"), ambient_C);
    double P = NUM("steady_power_W"), Iss = NUM("steady_current_A");
    char b1[48], b2[48], b3[48];
    fprintf(fp, "    steady state %.2f%s degC at %.4g%s A (%.3g%s W, R %.1f ohm)\n",
            NUM("steady_C"), pm(d, "steady_C", 0, b1, sizeof b1), Iss,
            pm(d, "steady_current_A", 0, b2, sizeof b2), P,
            pm(d, "steady_power_W", 0, b3, sizeof b3), NUM("steady_resistance_ohm"));
    if (encapsulated)
        fprintf(fp, "    the encapsulation's surface over it (an IR thermometer's reading): "
                    "%.1f%s degC\n",
                NUM("surface_C"), pm(d, "surface_C", 0, b1, sizeof b1));
    if (isfinite(NUM("time_to_tg_s")))
        fprintf(fp, "    time to reach Tg = %.1f degC: %.1f%s s\n", tg_C, NUM("time_to_tg_s"),
                pm(d, "time_to_tg_s", 0, b1, sizeof b1));
    else
        fprintf(fp, "    Tg = %.1f degC is not reached\n", tg_C);
    if (isfinite(NUM("cooling_time_s")))
        fprintf(fp, "    cooling to within 1 K of ambient after switch-off: %.1f%s s\n",
                NUM("cooling_time_s"), pm(d, "cooling_time_s", 0, b1, sizeof b1));
    else if (isfinite(NUM("time_to_tg_s")))
        fprintf(fp, "    not back within 1 K of ambient by t = %g s (--duration)\n",
                SNUM(s, "duration_s"));
    json_t *net = json_object_get(d, "network");
    fprintf(fp, "    network: C1 %.3g J/K, C2 %.3g J/K, G12 %.3g W/K, H1 %.3g W/K, H2 %.3g W/K\n",
            json_number_value(json_object_get(net, "C1_J_per_K")),
            json_number_value(json_object_get(net, "C2_J_per_K")),
            json_number_value(json_object_get(net, "G12_W_per_K")),
            json_number_value(json_object_get(net, "H1_W_per_K")),
            json_number_value(json_object_get(net, "H2_W_per_K")));
#undef NUM
}

/* Bending's rows as text or CSV, a column per joint of the actuator.
 * Inputs:  d the bending document; fp the stream; csv 1 for CSV
 * Returns: nothing (the caller checks fp's error state). */
static void bending_text(const json_t *d, FILE *fp, int csv)
{
    const json_t *s = json_object_get(d, "setting");
    const json_t *given = json_object_get(s, "pressure_given");
    size_t np = json_array_size(given);
    /* the actuator's joints: as many as a row has */
    size_t nh = json_array_size(json_object_get(json_array_get(json_object_get(d, "rows"), 0),
                                                "joint_deg"));
    if (csv) {
        fputs("pressure_psi,active", fp);
        for (size_t h = 0; h < nh; h++)
            fprintf(fp, ",joint%zu_deg", h + 1);
        fputs(",tip_x_mm,tip_y_mm,tip_angle_deg\n", fp);
    } else {
        /* one drive per hinge: each driven hinge's own temperature */
        const json_t *dr = json_object_get(json_object_get(d, "drives"), "hinge_temperature_C");
        char at[200] = "";
        size_t o = 0;
        for (size_t h = 0; json_is_array(dr) && h < json_array_size(dr) && o + 16 < sizeof at;
             h++) {
            const json_t *T = json_array_get(dr, h);
            o += (size_t)snprintf(at + o, sizeof at - o, json_is_number(T) ? "%s%.1f" : "%s-",
                                  h ? ", " : "", json_number_value(T));
        }
        if (o)
            fprintf(fp, "Bending (%s silicone; each hinge at its own drive: %s degC, the "
                        "others at %.1f degC)\n    %8s %6s",
                    json_is_true(json_object_get(s, "nonlinear")) ? "Ogden" : "linearised", at,
                    SNUM(s, "ambient_C"), json_string_value(json_object_get(s, "pressure_unit")),
                    "active");
        else
            fprintf(fp, "Bending (%s silicone; activated hinges at %.1f degC, the others at "
                        "%.1f degC)\n    %8s %6s",
                    json_is_true(json_object_get(s, "nonlinear")) ? "Ogden" : "linearised",
                    json_number_value(json_object_get(d, "hinge_temperature_C")),
                    SNUM(s, "ambient_C"), json_string_value(json_object_get(s, "pressure_unit")),
                    "active");
        for (size_t h = 0; h < nh; h++) {
            char name[16];
            snprintf(name, sizeof name, "joint%zu", h + 1);
            fprintf(fp, " %8s%-12s", name, "");
        }
        fprintf(fp, "   %s\n", "tip x, y (mm), angle (deg)");
    }
    size_t k;
    json_t *row;
    json_array_foreach(json_object_get(d, "rows"), k, row)
    {
        json_t *j = json_object_get(row, "joint_deg");
        double psi = json_number_value(json_object_get(row, "pressure_psi"));
        const char *an = json_string_value(json_object_get(row, "active"));
        double tx = json_number_value(json_object_get(row, "tip_x_mm")),
               ty = json_number_value(json_object_get(row, "tip_y_mm")),
               ta = json_number_value(json_object_get(row, "tip_angle_deg"));
        if (csv) {
            fprintf(fp, "%g,%s", psi, an);
            for (size_t h = 0; h < nh; h++)
                fprintf(fp, ",%.4g", json_number_value(json_array_get(j, h)));
            fprintf(fp, ",%.4g,%.4g,%.4g\n", tx, ty, ta);
        } else {
            char b[48];
            fprintf(fp, "    %8g %6s", np ? SAT(s, "pressure_given", k % np) : psi, an);
            for (size_t h = 0; h < nh; h++)
                fprintf(fp, " %8.2f%-12s", json_number_value(json_array_get(j, h)),
                        pm(row, "joint_deg", h, b, sizeof b));
            fprintf(fp, "   %.1f, %.1f, %.1f\n", tx, ty, ta);
        }
    }
}

/* The protocol in time: CSV per step, or what it reached and ended at.
 * Inputs:  d the transient document; fp the stream; csv 1 for CSV
 * Returns: nothing (the caller checks fp's error state). */
static void transient_text(const json_t *d, FILE *fp, int csv)
{
    json_t *L = json_object_get(d, "locked_joint_deg");
    size_t nh = json_array_size(L);
    if (nh > MF_HINGES_MAX)
        nh = MF_HINGES_MAX; /* not the library's document */
    char jn[MF_HINGES_MAX][16];
    const char *cols[5 + MF_HINGES_MAX] = {"time_s", "current_A", "hinge_C", "E_hinge_Pa",
                                           "pressure_psi"};
    for (size_t h = 0; h < nh; h++) {
        snprintf(jn[h], sizeof jn[h], "joint%zu_deg", h + 1);
        cols[5 + h] = jn[h];
    }
    size_t nc = 5 + nh, n = json_array_size(json_object_get(d, "time_s"));
    if (csv) {
        csv_history(fp, d, cols, nc);
        return;
    }
    json_t *p = json_object_get(d, "protocol");
    /* one drive per hinge: each driven hinge's value, in hinge order */
    char drv[160];
    size_t o = 0;
    json_t *eh;
    size_t ih;
    json_array_foreach(json_object_get(d, "hinges"), ih, eh)
        if (o + 16 < sizeof drv)
            o += (size_t)snprintf(drv + o, sizeof drv - o, "%s%g", ih ? ", " : "",
                                  json_number_value(json_object_get(eh, "drive_value")));
    if (!o)
        snprintf(drv, sizeof drv, "%g", json_number_value(json_object_get(p, "drive_value")));
    fprintf(fp, "Protocol: %g psi held to %g s, hinges %s heated at %s %s for %g s\n",
            json_number_value(json_object_get(p, "pressure_psi")),
            json_number_value(json_object_get(p, "release_s")),
            json_string_value(json_object_get(p, "active")), drv,
            strcmp(json_string_value(json_object_get(p, "drive")), "voltage") ? "A" : "V",
            json_number_value(json_object_get(p, "on_s")));
    if (o)
        fputs("    (the hinge's temperature below: the hottest hinge's)\n", fp);
    char b[2][48];
    /* a hinge that never reaches Tg has no time to it (null in the
     * document): said, never "at 0.0 s" */
    char tg[96];
    if (json_is_number(json_object_get(d, "time_to_tg_s")))
        snprintf(tg, sizeof tg, "Tg reached at %.1f%s s",
                 json_number_value(json_object_get(d, "time_to_tg_s")),
                 pm(d, "time_to_tg_s", 0, b[1], sizeof b[1]));
    else
        snprintf(tg, sizeof tg, "Tg = %.1f degC not reached",
                 SNUM(json_object_get(d, "setting"), "tg_C"));
    fprintf(fp, "    hinge up to %.1f%s degC (%s); joints up to",
            json_number_value(json_object_get(d, "max_hinge_C")),
            pm(d, "max_hinge_C", 0, b[0], sizeof b[0]), tg);
    for (size_t h = 0; h < nh; h++) {
        double jmax = 0;
        for (size_t k = 0; k < n; k++)
            jmax = fmax(jmax, json_number_value(json_array_get(json_object_get(d, jn[h]), k)));
        fprintf(fp, " %.2f", jmax);
    }
    fprintf(fp, " deg under the pressure\n    after the release, at %g s:",
            json_number_value(json_array_get(json_object_get(d, "time_s"), n ? n - 1 : 0)));
    for (size_t h = 0; h < nh; h++)
        fprintf(fp, " %.2f%s", json_number_value(json_array_get(L, h)),
                pm(d, "locked_joint_deg", h, b[0], sizeof b[0]));
    fputs(" deg\n", fp);
}

/* Inputs:  d the lock document; fp the stream
 * Returns: nothing (the caller checks fp's error state). */
static void lock_text(const json_t *d, FILE *fp)
{
    json_t *ad = json_object_get(d, "active_joint_deg"), *ld = json_object_get(d, "locked_joint_deg");
#define AT(a, i) json_number_value(json_array_get(a, i))
    char b[48];
    int lh = (int)json_integer_value(json_object_get(d, "limiting_hinge"));
    char open[64];
    json_t *obj = json_object_get(d, "object_mm");
    if (json_is_number(obj))
        snprintf(open, sizeof open, "a %g mm object dropped", json_number_value(obj));
    else
        snprintf(open, sizeof open, "a hinge turning by %g deg",
                 json_number_value(json_object_get(d, "tolerance_deg")));
    const char *gov = json_string_value(json_object_get(d, "payload_governing"));
    char where[32] = "between hinges";
    if (gov && strcmp(gov, "object_drop") == 0)
        snprintf(where, sizeof where, "the finger as a whole");
    else if (lh)
        snprintf(where, sizeof where, "hinge %d", lh);
    fprintf(fp, "Lock at %g psi, hinges %s: active",
            json_number_value(json_object_get(d, "pressure_psi")),
            json_string_value(json_object_get(d, "active")));
    for (size_t h = 0; h < json_array_size(ad); h++)
        fprintf(fp, " %.2f", AT(ad, h));
    fputs(" deg -> locked", fp);
    for (size_t h = 0; h < json_array_size(ld); h++)
        fprintf(fp, " %.2f", AT(ld, h));
    fprintf(fp, " deg after pressure off\n    tip payload (%s state; the first failure "
                "below, or the opening: %s): %.0f%s g by %s, %s; the paper held %.0f g "
                "without dropping it\n",
            json_string_value(json_object_get(d, "payload_state")), open,
            json_number_value(json_object_get(d, "max_payload_g")),
            pm(d, "max_payload_g", 0, b, sizeof b), gov ? gov : "?", where,
            json_number_value(json_object_get(d, "paper_payload_g")));
    size_t k;
    json_t *h;
    json_array_foreach(json_object_get(d, "payload_limits"), k, h)
    {
        json_t *l = json_object_get(h, "load_g");
        int hn = (int)json_integer_value(json_object_get(h, "hinge"));
        if (json_is_number(l) && !json_object_get(h, "hinge"))
            fprintf(fp, "        %-18s %8.0f g (a %g mm object)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l),
                    json_number_value(json_object_get(h, "object_mm")));
        else if (json_is_number(l) && hn)
            fprintf(fp, "        %-18s %8.0f g (hinge %d)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l), hn);
        else if (json_is_number(l))
            fprintf(fp, "        %-18s %8.0f g (the stretch from %.0f mm)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l),
                    json_number_value(json_object_get(h, "at_mm")));
        else
            fprintf(fp, "        %-18s %8s   %s\n",
                    json_string_value(json_object_get(h, "criterion")), "-",
                    json_string_value(json_object_get(h, "text")));
    }
    /* a failure below the paper's demonstration, flagged where it is
     * printed (the assumptions in full: the document's note) */
    json_array_foreach(json_object_get(json_object_get(d, "paper_payload"), "below"), k, h)
    {
        json_t *dn = json_object_get(h, "load_g_pointing_down");
        fprintf(fp, "        ! %s at %.0f g: below the %.0f g the paper's finger held without "
                    "failure: it rests on assumptions (the note names them)\n",
                json_string_value(json_object_get(h, "criterion")),
                json_number_value(json_object_get(h, "load_g")),
                json_number_value(json_object_get(json_object_get(d, "paper_payload"), "held_g")));
        if (json_is_number(dn))
            fprintf(fp, "          the same with the finger pointing down (--mount 90): %.0f g\n",
                    json_number_value(dn));
    }
    json_array_foreach(json_object_get(d, "hinges"), k, h)
        fprintf(fp, "    hinge %d: bent at %.1f degC, fixity %.3f: %.2f deg fixed, %.2f locked, "
                    "%.2f recovered\n",
                (int)json_integer_value(json_object_get(h, "hinge")),
                json_number_value(json_object_get(h, "temperature_C")),
                json_number_value(json_object_get(h, "fixity")),
                json_number_value(json_object_get(h, "fixed_deg")),
                json_number_value(json_object_get(h, "locked_deg")),
                json_number_value(json_object_get(h, "recovered_deg")));
    json_t *t = json_object_get(d, "time_to_lock_s");
    if (json_is_number(t))
        fprintf(fp, "    time to lock after switch-off: %.1f s (cooled to %.1f degC, E back to "
                    "90 %% of its ambient value)\n",
                json_number_value(t),
                json_number_value(json_object_get(d, "lock_temperature_C")));
    else
        fprintf(fp, "    time to lock: none (%s)\n",
                json_string_value(json_object_get(json_object_get(d, "locking"),
                                                  "time_to_lock")));
#undef AT
}

/* The sensitivity (--sensitivity), after the prediction's text: per
 * scalar output its standard deviation and the inputs by their share of
 * its variance, largest first, those under 1 % summed. */
static void sensitivity_text(const json_t *d, FILE *fp)
{
    const json_t *all = json_object_get(d, "sensitivity");
    if (!json_is_array(all))
        return;
    fputs("Sensitivity (linearised, GUM: each input's share of the output's variance)\n", fp);
    size_t i, k;
    json_t *s, *in;
    json_array_foreach(all, i, s)
    {
        json_t *sd = json_object_get(s, "sd");
        fprintf(fp, "    %s", json_string_value(json_object_get(s, "output")));
        if (!json_is_number(sd)) {
            fputs(": no variance (not defined here, or every input held exact)\n", fp);
            continue;
        }
        fprintf(fp, " (sd %.3g):", json_number_value(sd));
        double rest = 0;
        int first = 1;
        json_array_foreach(json_object_get(s, "inputs"), k, in)
        {
            double sh = json_number_value(json_object_get(in, "share"));
            if (sh >= 0.01) {
                fprintf(fp, "%s %s %.0f %%", first ? "" : ",",
                        json_string_value(json_object_get(in, "input")), 100 * sh);
                first = 0;
            } else {
                rest += sh;
            }
        }
        if (rest > 0)
            fprintf(fp, ", the rest %.1f %%", 100 * rest);
        fputc('\n', fp);
    }
}

int mf_report_predict(FILE *fp, const json_t *doc, const char *what, int csv)
{
    if (!fp || !json_is_object(doc) || !json_is_object(json_object_get(doc, "setting")) ||
        !what)
        return MF_EINVAL;
    if (strcmp(what, "heating") == 0)
        heating_text(doc, fp, csv);
    else if (strcmp(what, "bending") == 0) {
        bending_text(doc, fp, csv);
        if (!csv) /* the comparison (--compare), from the document */
            mf_report_comparison_doc(fp, json_object_get(doc, "comparison"));
    } else if (strcmp(what, "lock") == 0)
        lock_text(doc, fp);
    else if (strcmp(what, "transient") == 0)
        transient_text(doc, fp, csv);
    else
        return MF_EINVAL;
    if (!csv)
        sensitivity_text(doc, fp);
    return ferror(fp) ? MF_EIO : MF_OK;
}

struct text_ctx {
    const json_t *doc;
    const char *what;
    int csv, rc;
};

static void write_text(FILE *fp, const void *ctx)
{
    struct text_ctx *t = (struct text_ctx *)ctx;
    t->rc = mf_report_predict(fp, t->doc, t->what, t->csv);
}

char *mf_report_predict_text(const char *doc_json, const char *what, int csv)
{
    json_t *doc = doc_json ? json_loads(doc_json, 0, NULL) : NULL;
    struct text_ctx t = {doc, what, csv, MF_EINVAL};
    char *s = doc ? mf_memtext(write_text, &t) : NULL;
    json_decref(doc);
    if (s && t.rc != MF_OK) {
        free(s);
        s = NULL;
    }
    return s;
}
