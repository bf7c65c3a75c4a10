/* lm_impl.h: internal to lumped/ -- the nonlinear right-hand sides used by the transient. */
#ifndef LM_IMPL_H
#define LM_IMPL_H
#include "lm.h"

/* y = [q1, q2, q1', q2'] -> ydot; also returns the contact sliding-velocity measure. */
void lm_rhs(const lm_config *cfg, double mu, double d, const double *y, double *ydot);
/* Static equilibrium of the nonlinear model about which the transient starts (q, 2 values). */
int lm_equilibrium(const lm_config *cfg, double mu, double d, double *q, sq_error *err);
/* Contact velocity measure of state y (drum: lambda d s |r'|, belt: |x'|), m/s. */
double lm_contact_velocity(const lm_config *cfg, double d, const double *y);
double lm_sliding_velocity(const lm_config *cfg);
#endif
