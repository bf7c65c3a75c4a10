/* cmd_cea.c: `squeal cea` -- the generic disc-pad study: pressed contact, Sq, real modes of the
 * pressed system and complex eigenvalues over mu. */
#include "cli.h"
#include "../fe/fe.h"
#include "../fe/fe_study.h"
#include "../pipeline/pl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int cmd_cea(const cli_opts *o)
{
    fe_cea_study s;
    fe_cea_run r;
    sq_error err;
    sq_json j;
    sq_progress prog = {cli_progress, (void *)o};
    int rc, i, k;
    double t_files;
    sq_error_clear(&err);
    if ((rc = fe_cea_study_load(o->pos[0], o->sets, o->nsets, &s, &err)) != SQ_OK) return cli_fail(&err, rc);
    if ((rc = fe_cea_study_run(&s, &r, &prog, &err)) != SQ_OK) {
        fe_cea_study_free(&s);
        return cli_fail(&err, rc);
    }
    cli_warnings(&r.warn, NULL);
    t_files = sq_seconds();
    sq_json_init(&j);
    pl_cea_json(&s, &r, &j);
    if (!sq_json_text(&j)) rc = sq_error_set(&err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK && o->out) rc = pl_cea_outputs(o->out, &s, &r, sq_json_text(&j), &err);
    if (rc == SQ_OK && o->out && r.skin.nt > 0) { /* viewer.html: the corner and its unstable modes in 3-D */
        rc = pl_viewer_page(o->out, "squeal cea", &err);
        if (rc == SQ_OK) cli_viewer_assets(o->out, NULL);
    }
    t_files = sq_seconds() - t_files;
    if (rc == SQ_OK) {
        if (o->json) fputs(sq_json_text(&j), stdout);
        else {
            char damp[256];
            fe_cea_damping_text(&s, &r, damp, sizeof damp);
            printf("squeal cea: %lld DOF, %d real modes up to %.0f Hz; damping: %s\n", (long long)r.dof, r.modes.n,
                   r.modes.n ? r.modes.freq_hz[r.modes.n - 1] : 0.0, damp);
            for (i = 0; i < r.npads; i++)
                printf("  pad %s: normal force %.1f N (clamp %.1f N), mean pressure %.4g Pa, Sq %.4g Pa, contact ratio %.3f\n",
                       s.pads[i].name, r.pad_stats[i].normal_force, r.applied_force, r.pad_stats[i].mean_pressure,
                       r.pad_stats[i].sq, r.pad_stats[i].contact_ratio);
            for (i = 0; i < r.nmu; i++) {
                int nu = 0;
                for (k = 0; k < r.ncmodes[i]; k++) nu += r.cmodes[i][k].unstable;
                printf("  mu = %.3f: %d unstable", s.mu[i], nu);
                for (k = 0; k < r.ncmodes[i]; k++)
                    if (r.cmodes[i][k].unstable)
                        printf("  %.0f Hz (%+.1f 1/s)", r.cmodes[i][k].freq_hz, r.cmodes[i][k].real_per_s);
                printf("\n");
            }
            if (s.map) { /* the map: all its unstable points, and the band (moan) apart */
                int q, nu = 0, best = -1;
                for (q = 0; q < r.nmapband; q++)
                    if (r.mapband[q][5] < -1e-9) { /* zeta < 0: growing */
                        nu++;
                        if (best < 0 || r.mapband[q][4] > r.mapband[best][4]) best = q;
                    }
                printf("  stability map: %d mu x %d pressures x %d speeds, %d unstable (mode, point) pairs; %.0f-%.0f Hz: %d of "
                       "%d unstable", s.n_mu, s.n_map_p, s.n_map_v, r.nmap, s.map_band[0], s.map_band[1], nu, r.nmapband);
                if (best >= 0)
                    printf(", strongest %.1f Hz %+.1f 1/s at mu %.2f, %.3g MPa, %.3g km/h", r.mapband[best][3], r.mapband[best][4],
                           r.mapband[best][0], r.mapband[best][1], r.mapband[best][2]);
                printf("\n");
            }
            if (r.nband > 0) { /* the band's real modes by where their kinetic energy is (fe_cea_band_modes) */
                int b;
                printf("  real modes in %.0f-%.0f Hz by their parts' kinetic energy (cea.json band_modes):", s.map_band[0],
                       s.map_band[1]);
                for (b = 0; b < r.nband; b++) {
                    char cls[128];
                    fe_band_mode_class(&r, &r.band[b], cls, sizeof cls);
                    printf("%s %.1f Hz %s", b ? "," : "", r.band[b].freq_hz, cls);
                }
                printf("\n");
            }
            printf("  time: static step %.1f s, real modes %.1f s, complex modes %.1f s, sensitivities and map %.1f s, "
                   "files %.1f s\n", r.seconds[0], r.seconds[1], r.seconds[2], r.seconds[3], t_files);
        }
    }
    sq_json_free(&j);
    fe_cea_run_free(&r);
    fe_cea_study_free(&s);
    return rc == SQ_OK ? 0 : cli_fail(&err, rc);
}
