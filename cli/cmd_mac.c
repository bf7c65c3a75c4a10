/* cmd_mac.c: `squeal mac RUN_A RUN_B` -- the MAC matrices between two finished runs' complex modes
 * (pipeline/mac.c). */
#include "cli.h"
#include "../pipeline/pl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int cmd_mac(const cli_opts *o)
{
    sq_error err;
    double dmin;
    int rc;
    const char *out = o->out ? o->out : "squeal_mac";
    sq_error_clear(&err);
    if (o->npos != 2) {
        fprintf(stderr, "squeal: mac needs two runs: RUN_A RUN_B (case directories or modes_shapes.bin files)\n");
        return 1;
    }
    if ((rc = pl_mac(o->pos[0], o->pos[1], out, &dmin, &err)) != SQ_OK) return cli_fail(&err, rc);
    if (o->json) {
        char path[4200];
        snprintf(path, sizeof path, "%s/mac.json", out);
        cli_cat(path);
    } else {
        size_t nb = strlen(o->pos[1]);
        if (nb > 4 && !strcmp(o->pos[1] + nb - 4, ".csv"))
            printf("squeal mac: %s against the measured shape %s: %s/mac.json, mac_ods.csv, ods_points.csv", o->pos[0],
                   o->pos[1], out);
        else
            printf("squeal mac: %s against %s: %s/mac.json, mac_mu*.csv, mac_mu*.png", o->pos[0], o->pos[1], out);
        if (!isnan(dmin)) printf(" (a run against itself: the smallest diagonal MAC %.15f)", dmin);
        printf("\n");
    }
    return 0;
}
