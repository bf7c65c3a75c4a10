/* ode.c: explicit Dormand-Prince 5(4) integration with error control, through SUNDIALS ARKODE
 * ERKStep, sampled at fixed output times. The only file that includes SUNDIALS. */
#include "sq.h"

#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>

typedef struct ode_ctx {
    sq_ode_rhs f;
    void *ctx;
} ode_ctx;

static int rhs(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    const ode_ctx *c = user;
    return c->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), c->ctx) == 0 ? 0 : -1;
}

int sq_ode_dopri(const sq_ode_problem *p, sq_error *err)
{
    SUNContext sctx = NULL;
    N_Vector y = NULL;
    void *mem = NULL;
    ode_ctx oc;
    double tret = 0, *yv;
    long i, nout;
    int rc = SQ_OK, k;
    if (!p || p->n <= 0 || !p->f || !p->y0 || !(p->t_end > 0) || !(p->dt_out > 0) ||
        !(p->rtol > 0) || !(p->atol > 0))
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL,
                            "sq_ode_dopri: bad problem definition");
    oc.f = p->f;
    oc.ctx = p->ctx;
    nout = (long)floor(p->t_end / p->dt_out + 1e-9);
    if (SUNContext_Create(NULL, &sctx) != 0 || !(y = N_VNew_Serial(p->n, sctx))) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, "SUNDIALS", NULL, NULL,
                          "cannot create the integrator context");
        goto done;
    }
    yv = N_VGetArrayPointer(y);
    for (k = 0; k < p->n; k++) yv[k] = p->y0[k];
    mem = ERKStepCreate(rhs, 0.0, y, sctx);
    if (!mem || ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5) != ARK_SUCCESS ||
        ERKStepSStolerances(mem, p->rtol, p->atol) != ARK_SUCCESS ||
        ERKStepSetUserData(mem, &oc) != ARK_SUCCESS ||
        ERKStepSetMaxNumSteps(mem, 1000000) != ARK_SUCCESS) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "ARKODE", NULL, NULL,
                          "cannot set up the Dormand-Prince integrator");
        goto done;
    }
    if (p->sample && p->sample(0.0, yv, p->sample_ctx) != 0) {
        rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "integration", NULL, NULL,
                          "stopped by the sampler at t = 0");
        goto done;
    }
    for (i = 1; i <= nout; i++) {
        double tout = (double)i * p->dt_out;
        int flag = ERKStepEvolve(mem, tout, y, &tret, ARK_NORMAL);
        if (flag < 0) {
            rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "integration", NULL, NULL,
                              "ARKODE ERKStepEvolve failed at t = %g s (flag %d)", tret, flag);
            goto done;
        }
        for (k = 0; k < p->n; k++)
            if (!isfinite(yv[k]) || fabs(yv[k]) > p->y_limit) {
                rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "integration", NULL, NULL,
                                  "the response diverged at t = %g s (|y[%d]| > %g)", tout, k,
                                  p->y_limit);
                goto done;
            }
        if (p->sample && p->sample(tout, yv, p->sample_ctx) != 0) {
            rc = sq_error_set(err, SQ_ERR_NUMERIC, NULL, 0, 0, "integration", NULL, NULL,
                              "stopped by the sampler at t = %g s", tout);
            goto done;
        }
    }
done:
    if (mem) ERKStepFree(&mem);
    if (y) N_VDestroy(y);
    if (sctx) SUNContext_Free(&sctx);
    return rc;
}
