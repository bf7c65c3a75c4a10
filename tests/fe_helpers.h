/* fe_helpers.h: checks on a corner's CEA run shared by the wheel and suspension tests. */
#ifndef TEST_FE_HELPERS_H
#define TEST_FE_HELPERS_H

#include "fe/fe.h"
#include "fe/fe_study.h"

/* The sum of the real parts of all 2m roots of run r's reduced problem at mu 0.3 with every
 * active pad pair's friction slope dmu/dv = 0, -0.5, -1 s/m (structural and gyroscopic terms off,
 * the run's viscous damping kept: a real state matrix, its roots in conjugate pairs) into sum[3];
 * the active pairs' count into *npairs. The friction damping c_f = dmu/dv N0 a a^T enters
 * [[0, I], [-K, -C]], whose trace is -tr(C): a negative slope raises the sum by exactly -tr(c_f),
 * linear in the slope. Fails the test on a solver error. */
void th_slope_sums(const fe_cea_study *s, const fe_cea_run *r, double sum[3], int *npairs);

#endif
