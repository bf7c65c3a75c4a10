/* pl_impl.h: internal to pipeline/ -- the parts of the report in their own files. */
#ifndef PL_IMPL_H
#define PL_IMPL_H
#include "pl.h"

#include <math.h>
#include <stdint.h>

/* A growing mode, as the CEA flags it (fe_cea_mode.unstable): Re(lambda) > 1e-9 |lambda|, so a
 * neutral mode's round-off (1e-13 1/s) is not growth. */
static inline int pl_grows(double freq_hz, double real_per_s)
{
    return real_per_s > 1e-9 * hypot(2 * 3.14159265358979323846 * freq_hz, real_per_s);
}

/* A run's pads and joints as the case file has them (at most max), and their JSON arrays "pads"
 * and "joints" (shared by cea.json and case.json). */
int pl_pads_of(const fe_cea_study *s, const fe_cea_run *r, pl_pad *pad, int max);
int pl_joints_of(const fe_cea_study *s, const fe_cea_run *r, pl_joint *joint, int max);
void pl_pads_json(sq_json *j, const pl_pad *pad, int n);
void pl_joints_json(sq_json *j, const pl_joint *joint, int n);

/* An unstable mode's energies from the FE run (mode k of mu step i) as the case file has them,
 * and their JSON (the parts' shares, the rests, the pads' friction work over the mode's energy,
 * the growth it gives) into the current object (shared by cea.json and case.json). */
void pl_energy_of(const fe_cea_run *r, int i, const fe_cea_energy *en, double mu, pl_energy *e);
void pl_energy_json(sq_json *j, const pl_energy *e, const char (*part)[32], int np, int npads);
/* The sensitivities' parameters of run r into sp (the count), an unstable mode's (sens at mu step
 * i) into e; the JSON of one mode's: an array "sensitivities" of {parameter, unit, d_real_per_s,
 * d_freq_hz, and the changes a 10 % increase of the parameter gives}. */
int pl_sparams_of(const fe_cea_run *r, pl_sparam *sp);
void pl_sens_of(const fe_cea_run *r, int i, const fe_cea_sens *sv, double mu, pl_sens *e);
void pl_sens_json(sq_json *j, const pl_sens *e, const pl_sparam *sp, int n);
void pl_sparams_json(sq_json *j, const pl_sparam *sp, int n);

/* The modes of every case matched to the reference case's at each mu by MAC of their shapes
 * (modes_shapes.bin): report_modes.csv in dir, and into h the seed's squeal criterion for case
 * sc -- its modes unstable that are stable (or absent) in the reference ref. */
int pl_report_modes(const char *dir, const pl_case *rows, int n, int ref, int sc, sq_buf *h, sq_error *err);

/* A sweep's basis (basis.c, pipeline.reuse): the basis case's static state and real modes. */
typedef struct pl_basis {
    char name[64];                 /* the case it is of */
    fe_contact_result contact;     /* u [nfull], active [np], np: a static step's start */
    fe_modes modes;                /* its modes and the guards above the band */
    fe_cea_bearing_lin bearing;    /* where its static step linearised the hub unit */
} pl_basis;
/* basis.bin at path of case name's run r; the same read back (nfull: the corner's 6 x nodes,
 * else an error naming the file). */
int pl_basis_write(const char *path, const char *name, const fe_cea_run *r, const fe_cea_bearing_lin *bl, sq_error *err);
int pl_basis_read(const char *path, int64_t nfull, pl_basis *b, sq_error *err);
void pl_basis_free(pl_basis *b);

#endif
