/* run.h: the pipeline's result files (squeal run, squeal compare) and its report. */
#ifndef CLI_RUN_H
#define CLI_RUN_H

#include "../core/sq.h"
#include "../mbd/mbd.h"

#define RUN_CASE_FORMAT "squeal.case/1"
#define RUN_MAX_PADS 4
#define RUN_MAX_MU 16
#define RUN_MAX_UNSTABLE 64
#define RUN_MAX_PARTS 40

/* One case's summary, read back from its case.json. */
typedef struct run_row {
    char name[64];
    double swa;                      /* steering-wheel angle, deg */
    int from_mbd, measured;
    double ltr, ltr_roll, roll_deg;
    int npads;
    char pad[RUN_MAX_PADS][32];
    double sq[RUN_MAX_PADS], mean_p[RUN_MAX_PADS], cr[RUN_MAX_PADS], fn[RUN_MAX_PADS];
    double ct[RUN_MAX_PADS], crad[RUN_MAX_PADS]; /* centre of pressure: tangential, radial, mm */
    double defl[4];                  /* a_x1 a_z1 a_x2 a_z2, rad */
    double tilt[RUN_MAX_PADS][2];    /* backplate against the ring under the pad, about the pad's
                                      * radial and tangential axes, rad (NaN: not reported) */
    /* attribution against the reference case (none: nattr 0): per input, then the sum of the
     * parts, the full change and the gap (full - sum), the Sq change per pad in % of the
     * reference's Sq and the contact points that changed state */
    int nattr;
    char attr_ref[64];
    char attr_name[RUN_MAX_PARTS][48];
    double attr_dsq[RUN_MAX_PARTS + 3][RUN_MAX_PADS];
    int attr_changed[RUN_MAX_PARTS + 3];
    double gravity_mrad, gravity_bound_N;
    int dof, nmu;
    double mu[RUN_MAX_MU];
    int nun[RUN_MAX_MU];
    double un[RUN_MAX_MU][RUN_MAX_UNSTABLE][3]; /* freq Hz, real 1/s, damping ratio */
} run_row;

/* 1 if casedir/case.json is a complete result (format RUN_CASE_FORMAT). */
int cli_run_case_done(const char *casedir);
int cli_run_row_read(const char *casedir, run_row *row, sq_error *err);
/* report.html, report_cases.csv, report_unstable.csv, report.json and the plots in dir from the
 * case.json of the named cases. */
int cli_run_report(const char *dir, const char *config, const char *const *names, int n,
                   const mbd_pipeline *pipe, sq_error *err);
/* compare.html of two finished cases side by side. */
int cli_run_compare(const char *dir, const char *a, const char *b, sq_error *err);

#endif
