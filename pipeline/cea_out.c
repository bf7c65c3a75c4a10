/* cea_out.c: the results of one CEA run as files -- cea.json (squeal.cea/1), the complex modes
 * and pressures as CSV, the pads' filled pressure maps, the root locus, the VTU shapes and the
 * stability map; shared by squeal cea and every case of the pipeline. */
#include "pl_impl.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* the band mode (fe_cea_band_modes) of real mode j, or NULL: j is outside map.band_hz */
static const fe_band_mode *band_of(const fe_cea_run *r, int j)
{
    int b;
    for (b = 0; b < r->nband; b++)
        if (r->band[b].mode == j) return &r->band[b];
    return NULL;
}

/* the real modes in map.band_hz by their parts' kinetic energy (cea.json band_modes) */
static void band_json(const fe_cea_study *s, const fe_cea_run *r, sq_json *j)
{
    int b, p;
    char cls[128];
    if (r->nband == 0) return;
    sq_json_object_begin(j, "band_modes");
    sq_json_num(j, "low_hz", s->map_band[0]);
    sq_json_num(j, "high_hz", s->map_band[1]);
    sq_json_str(j, "rule", "each real mode's kinetic energy phi^T M phi split over energy.element_sets, the point "
                           "masses (the tyre's belt and beads) and the rest; spin: the share of a part's motion (lumped mass "
                           "weights) that is a rigid turn about the disc axis; class: the tyre's belt when the point "
                           "masses hold 3/4 or more, else the part with the largest share (or the rest), "
                           "'the whole corner along x (fore-aft)' (y, z) when a rigid shift of every node holds 0.5 or more "
                           "of the motion, 'PART turning about the axle' when its spin is 0.5 or more, else 'PART along x (fore-aft)' (y "
                           "lateral, z vertical) when a rigid shift along that axis holds 0.5 or more of its motion");
    sq_json_array_begin(j, "modes");
    for (b = 0; b < r->nband; b++) {
        const fe_band_mode *bm = &r->band[b];
        sq_json_object_begin(j, NULL);
        sq_json_int(j, "real_mode", bm->mode + 1);
        sq_json_num(j, "freq_hz", bm->freq_hz);
        fe_band_mode_class(r, bm, cls, sizeof cls);
        sq_json_str(j, "class", cls);
        sq_json_object_begin(j, "kinetic");
        for (p = 0; p < r->nparts; p++) sq_json_num(j, r->energy_part[p], bm->kinetic[p]);
        sq_json_num(j, "point_masses", bm->masses);
        sq_json_num(j, "rest", bm->rest);
        sq_json_object_end(j);
        sq_json_object_begin(j, "spin");
        for (p = 0; p < r->nparts; p++) sq_json_num(j, r->energy_part[p], bm->spin[p]);
        sq_json_object_end(j);
        sq_json_nums(j, "whole_shift_xyz", bm->whole_shift, 3);
        sq_json_object_begin(j, "shift_xyz");
        for (p = 0; p < r->nparts; p++) sq_json_nums(j, r->energy_part[p], bm->shift[p], 3);
        sq_json_object_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    sq_json_object_end(j);
}

static void pads_json(const fe_cea_study *s, const fe_cea_run *r, sq_json *j)
{
    pl_pad pad[FE_MAX_PADS];
    pl_joint joint[PL_MAX_JOINTS];
    pl_pads_json(j, pad, pl_pads_of(s, r, pad, FE_MAX_PADS));
    pl_joints_json(j, joint, pl_joints_of(s, r, joint, PL_MAX_JOINTS));
}

/* An unstable mode's energy shares per element set and its pads' friction work. */
static void energy_json(const fe_cea_run *r, int i, const fe_cea_energy *en, double mu, sq_json *j)
{
    pl_energy e;
    pl_energy_of(r, i, en, mu, &e);
    sq_json_object_begin(j, "energy");
    pl_energy_json(j, &e, (const char(*)[32])r->energy_part, r->nparts, r->npads);
    sq_json_object_end(j);
}

void pl_cea_json(const fe_cea_study *s, const fe_cea_run *r, sq_json *j)
{
    int i, k, e;
    sq_json_object_begin(j, NULL);
    sq_json_header(j, "squeal.cea/1");
    sq_json_int(j, "dof", (long)r->dof);
    sq_json_str(j, "damping_ratio_definition", "zeta = -Re(lambda)/|lambda| (Abaqus prints -2 Re/Im)");
    sq_json_warnings(j, "warnings", &r->warn);
    sq_json_num(j, "applied_force_N", r->applied_force);
    sq_json_num(j, "disc_spin_rad_per_s", s->speed_kmh / 3.6 / s->rolling_radius);
    sq_json_bool(j, "gyroscopic", r->gyro != NULL);
    {
        char damp[256];
        fe_cea_damping_text(s, r, damp, sizeof damp);
        sq_json_str(j, "cea_damping", damp);
    }
    sq_json_int(j, "contact_iterations", r->contact.iterations);
    sq_json_int(j, "contact_factorisations", r->contact.factorisations);
    sq_json_bool(j, "contact_started_from_basis", r->contact_started);
    sq_json_str(j, "real_modes_method", pl_case_method(r->modes_method));
    if (r->ritz_steps > 0) {
        sq_json_int(j, "subspace_steps", r->ritz_steps);
        sq_json_num(j, "subspace_worst_residual", r->ritz_residual);
    }
    sq_json_str(j, "contact_law", s->law_curve ? "curve" : "linear");
    if (r->nsparam > 0) { /* what the modes' "sensitivities" are with respect to, and what they leave out */
        pl_sparam sp[PL_MAX_SPARAM];
        pl_sparams_json(j, sp, pl_sparams_of(r, sp));
        sq_json_str(j, "sensitivities_leave_out",
                    "changes of the active set and of the joints' stick/slip states (jumps, not slopes), the hub "
                    "bearing's relinearisation at its new load, the modal damping ratio's 2 zeta w with w, the "
                    "gyroscopic matrix with the disc's density; the static state's change enters with contact.law "
                    "curve or friction.static_excess > 0 (the linear penalty's tangents are constant)");
    }
    sq_json_object_begin(j, "bearing");
    sq_json_str(j, "model", s->bearing_model ? "hertz" : "deck");
    if (s->bearing_model) { /* what the hub unit's connector was given */
        sq_json_num(j, "radial_N_per_m", s->bearing.radial);
        sq_json_num(j, "axial_N_per_m", s->bearing.axial);
        sq_json_num(j, "tilting_Nm_per_rad", s->bearing.tilting);
        sq_json_num(j, "tilting_factor", s->bearing_tilt_factor);
        sq_json_num(j, "ball_load_N", s->bearing.ball_load);
        sq_json_num(j, "ball_stiffness_N_per_m", s->bearing.ball_stiffness);
        sq_json_nums(j, "contact_approach_m", s->bearing.delta, 2);
        sq_json_nums(j, "contact_ellipse_aspect", s->bearing.kappa, 2);
        sq_json_bool(j, "at_operating_load", s->bearing_at_load);
        if (s->bearing_at_load) { /* where the static step linearised it (bearing frame: e1, e2, the axis) */
            const double *K = r->bearing_state.K;
            sq_json_int(j, "static_solves", r->bearing_passes);
            sq_json_nums(j, "load_N", r->bearing_load, 3);
            sq_json_nums(j, "load_Nm", r->bearing_load + 3, 3);
            sq_json_int(j, "balls_loaded", r->bearing_state.loaded);
            sq_json_num(j, "ball_load_max_N", r->bearing_state.qmax);
            sq_json_num(j, "operating_radial_N_per_m", 0.5 * (K[0] + K[7]));
            sq_json_num(j, "operating_axial_N_per_m", K[14]);
            sq_json_num(j, "operating_tilting_Nm_per_rad", 0.5 * (K[21] + K[28]));
        }
    }
    sq_json_object_end(j);
    pads_json(s, r, j);
    sq_json_array_begin(j, "real_modes_hz");
    for (i = 0; i < r->modes.n; i++) sq_json_num(j, NULL, r->modes.freq_hz[i]);
    sq_json_array_end(j);
    sq_json_str(j, "mode_id_rule", "along the mu list: a mode keeps the identity of the previous mu's mode it "
                                   "matches by MAC >= 0.5 of the modal coordinates (mass-weighted shapes), pairs in "
                                   "order of decreasing MAC; coalesced_with: the mode it has merged with (frequencies equal to "
                                   "1e-6, real parts split)");
    sq_json_array_begin(j, "cea");
    for (i = 0; i < r->nmu; i++) {
        sq_json_object_begin(j, NULL);
        sq_json_num(j, "mu", s->mu[i]);
        sq_json_array_begin(j, "modes");
        for (k = 0; k < r->ncmodes[i]; k++) {
            const fe_cea_mode *md = &r->cmodes[i][k];
            sq_json_object_begin(j, NULL);
            sq_json_num(j, "freq_hz", md->freq_hz);
            sq_json_num(j, "real_per_s", md->real_per_s);
            sq_json_num(j, "damping_ratio", md->damping_ratio);
            sq_json_bool(j, "unstable", md->unstable);
            if (md->real_mode >= 0) {
                const fe_band_mode *bm = band_of(r, md->real_mode);
                sq_json_int(j, "real_mode", md->real_mode + 1);
                sq_json_num(j, "real_mode_share", md->real_share);
                if (bm) {
                    char cls[128];
                    fe_band_mode_class(r, bm, cls, sizeof cls);
                    sq_json_str(j, "real_mode_class", cls);
                }
            }
            if (md->id > 0) {
                sq_json_int(j, "mode_id", md->id);
                sq_json_num(j, "mac_previous_mu", md->mac_prev);
                if (md->coalesced) sq_json_int(j, "coalesced_with", md->coalesced);
            }
            for (e = 0; e < r->nenergy[i]; e++)
                if (r->energy[i][e].cmode == k) energy_json(r, i, &r->energy[i][e], s->mu[i], j);
            for (e = 0; e < r->nsens[i]; e++)
                if (r->sens[i][e].cmode == k) {
                    pl_sens ps;
                    pl_sparam sp[PL_MAX_SPARAM];
                    int nsp = pl_sparams_of(r, sp);
                    pl_sens_of(r, i, &r->sens[i][e], s->mu[i], &ps);
                    pl_sens_json(j, &ps, sp, nsp);
                }
            sq_json_object_end(j);
        }
        sq_json_array_end(j);
        sq_json_object_end(j);
    }
    sq_json_array_end(j);
    band_json(s, r, j);
    sq_json_int(j, "stability_map_unstable_points", r->nmap);
    if (s->map) { /* the band's modes apart (the moan band): how many map points, how many unstable, the strongest */
        int q, nu = 0, best = -1;
        sq_json_object_begin(j, "stability_map_band");
        sq_json_num(j, "low_hz", s->map_band[0]);
        sq_json_num(j, "high_hz", s->map_band[1]);
        sq_json_int(j, "modes", r->nmapband);
        for (q = 0; q < r->nmapband; q++)
            if (r->mapband[q][5] < -1e-9) { /* zeta < 0: growing */
                nu++;
                if (best < 0 || r->mapband[q][4] > r->mapband[best][4]) best = q;
            }
        sq_json_int(j, "unstable", nu);
        if (best >= 0) {
            sq_json_object_begin(j, "strongest");
            sq_json_num(j, "mu", r->mapband[best][0]);
            sq_json_num(j, "pressure_MPa", r->mapband[best][1]);
            sq_json_num(j, "speed_kmh", r->mapband[best][2]);
            sq_json_num(j, "freq_hz", r->mapband[best][3]);
            sq_json_num(j, "real_per_s", r->mapband[best][4]);
            sq_json_object_end(j);
        }
        sq_json_object_end(j);
    }
    sq_json_config(j, "config", &fe_cea_schema, s);
    sq_json_object_end(j);
}

int pl_pad_maps(const char *path, const fe_cea_study *s, const fe_cea_run *r, const double *ref_p,
                 const char *ref_name, const double *ref_sq, sq_error *err)
{
    /* each pad in its own plane (tangential x radial), seed 001 Figure 10 style: the pressure, or
     * its change from the reference */
    double *x = sq_malloc(3 * (size_t)(r->cs.np ? r->cs.np : 1) * sizeof *x), *y, *pm;
    char title[FE_MAX_PADS][240];
    rp_patches mp[FE_MAX_PADS];
    int (*quads[FE_MAX_PADS])[4];
    int p, nq, i, rc = SQ_OK;
    if (!x) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    y = x + r->cs.np;
    pm = y + r->cs.np;
    for (i = 0; i < r->cs.np; i++) pm[i] = 1e-6 * (r->contact.pressure[i] - (ref_p ? ref_p[i] : 0));
    for (p = 0; p < r->npads; p++) quads[p] = NULL;
    for (p = 0; p < r->npads; p++) {
        const fe_pressure_stats *st = &r->pad_stats[p];
        int a = r->pad_first[p];
        for (i = a; i < a + r->pad_np[p]; i++)
            fe_cea_pad_plane(s, r, p, s->base.mesh->x + 3 * r->cs.pairs[i].slave, &x[i], &y[i]);
        if ((nq = fe_cea_pad_patches(s, r, p, &quads[p])) < 0) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            break;
        }
        if (ref_p)
            snprintf(title[p], sizeof title[p], "%s pad: pressure change from %s (Sq %.3g -> %.3g MPa, %+.2f %%)",
                     s->pads[p].name, ref_name ? ref_name : "the reference", 1e-6 * ref_sq[p], 1e-6 * st->sq,
                     100 * (st->sq / ref_sq[p] - 1));
        else
            snprintf(title[p], sizeof title[p], "%s pad at %.3g MPa: Sq %.3g MPa, contact ratio %.2f, %.0f N",
                     s->pads[p].name, s->pressure_MPa, 1e-6 * st->sq, st->contact_ratio, st->normal_force);
        mp[p] = (rp_patches){title[p], "tangential (sliding direction) [mm]", "radius [mm]",
                             ref_p ? "pressure change [MPa]" : "pressure [MPa]", x, y, pm,
                             (const int(*)[4])quads[p], (size_t)nq, ref_p != NULL};
    }
    if (rc == SQ_OK) rc = rp_patch_plot(path, mp, r->npads, 900, 430 * r->npads, err);
    for (p = 0; p < r->npads; p++) sq_free(quads[p]);
    sq_free(x);
    return rc;
}

/* open_in_paraview.py: the run's VTU files in ParaView, coloured sensibly -- the pressure by
 * CPRESS on the pads, each mode file warped by its first mode's real part and coloured by the
 * motion's magnitude (the names of the mode fields are read from the file). */
static int paraview_script(const char *dir, const fe_cea_study *s, const fe_cea_run *r, sq_error *err)
{
    sq_buf b;
    char path[4096];
    int i, rc;
    sq_buf_init(&b);
    sq_buf_puts(&b,
        "# open_in_paraview.py: this squeal run's results in ParaView (written by squeal).\n"
        "#   paraview --script=open_in_paraview.py      or      pvpython open_in_paraview.py\n"
        "# cea_pressure.vtu coloured by the contact pressure CPRESS (Pa; contact_area_m2 and pad beside\n"
        "# it); each cea_modes_mu*.vtu, the unstable complex modes at one mu, warped by its first mode's\n"
        "# real part and coloured by that mode's magnitude (|phi| per node). Other modes: pick their\n"
        "# *_re array in the Warp By Vector filter and their *_mag array to colour by.\n"
        "import os\n"
        "from paraview.simple import (ColorBy, GetActiveViewOrCreate, Hide, Render, ResetCamera, Show,\n"
        "                             WarpByVector, XMLUnstructuredGridReader)\n\n"
        "HERE = os.path.dirname(os.path.abspath(__file__))\n"
        "PRESSURE = 'cea_pressure.vtu'\n"
        "MODES = [");
    for (i = 0; i < r->nmu; i++)
        if (r->shape[i] && r->nshape[i] > 0) sq_buf_printf(&b, "'cea_modes_mu%.3f.vtu', ", s->mu[i]);
    sq_buf_puts(&b,
        "]\n\n"
        "view = GetActiveViewOrCreate('RenderView')\n"
        "pressure = XMLUnstructuredGridReader(registrationName=PRESSURE, FileName=[os.path.join(HERE, PRESSURE)])\n"
        "shown = Show(pressure, view)\n"
        "ColorBy(shown, ('POINTS', 'CPRESS'))\n"
        "shown.RescaleTransferFunctionToDataRange(True, False)\n"
        "shown.SetScalarBarVisibility(view, True)\n"
        "for name in MODES:\n"
        "    src = XMLUnstructuredGridReader(registrationName=name, FileName=[os.path.join(HERE, name)])\n"
        "    arrays = list(src.PointData.keys())\n"
        "    re = [a for a in arrays if a.endswith('_re')]\n"
        "    if not re:\n"
        "        continue\n"
        "    warp = WarpByVector(registrationName=name + ' ' + re[0][:-3], Input=src)\n"
        "    warp.Vectors = ['POINTS', re[0]]\n"
        "    warp.ScaleFactor = 0.01  # each mode's largest motion is 1: 10 mm on the model (an amplitude to see)\n"
        "    shown = Show(warp, view)\n"
        "    ColorBy(shown, ('POINTS', re[0][:-3] + '_mag'))\n"
        "    shown.RescaleTransferFunctionToDataRange(True, False)\n"
        "    Hide(warp, view)  # one at a time: the eye icon in the pipeline browser\n"
        "ResetCamera(view)\n"
        "Render(view)\n");
    if (b.failed) {
        sq_buf_free(&b);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    rc = sq_path_join(path, sizeof path, dir, "open_in_paraview.py", err);
    if (rc == SQ_OK) rc = sq_file_write_atomic(path, b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}

int pl_cea_outputs(const char *dir, const fe_cea_study *s, const fe_cea_run *r, const char *json, sq_error *err)
{
    char path[4096];
    sq_csv c;
    int i, k, rc;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "cea.json", err)) != SQ_OK) return rc;
    if ((rc = sq_file_write_atomic(path, json, strlen(json), err)) != SQ_OK) return rc;
    sq_csv_init(&c, "mu,mode,freq_hz,real_per_s,damping_ratio,unstable,mode_id,mac_previous_mu,coalesced_with,real_mode,"
                    "real_mode_share,real_mode_class");
    for (i = 0; i < r->nmu; i++)
        for (k = 0; k < r->ncmodes[i]; k++) {
            sq_csv_num(&c, s->mu[i]);
            sq_csv_num(&c, k + 1);
            sq_csv_num(&c, r->cmodes[i][k].freq_hz);
            sq_csv_num(&c, r->cmodes[i][k].real_per_s);
            sq_csv_num(&c, r->cmodes[i][k].damping_ratio);
            sq_csv_num(&c, r->cmodes[i][k].unstable);
            sq_csv_num(&c, r->cmodes[i][k].id);
            sq_csv_num(&c, r->cmodes[i][k].mac_prev);
            sq_csv_num(&c, r->cmodes[i][k].coalesced);
            sq_csv_num(&c, r->cmodes[i][k].real_mode + 1); /* 0: not computed */
            sq_csv_num(&c, r->cmodes[i][k].real_share);
            {
                const fe_band_mode *bm = r->cmodes[i][k].real_mode >= 0 ? band_of(r, r->cmodes[i][k].real_mode) : NULL;
                char cls[128] = "";
                if (bm) fe_band_mode_class(r, bm, cls, sizeof cls);
                sq_csv_str(&c, cls);
            }
            sq_csv_endrow(&c);
        }
    rc = sq_path_join(path, sizeof path, dir, "cea_modes.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    if (rc != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "modes_shapes.bin", err)) != SQ_OK) return rc;
    if ((rc = pl_shapes_write(path, s, r, err)) != SQ_OK) return rc;
    sq_csv_init(&c, "pad,node,x_m,y_m,z_m,area_m2,pressure_Pa,closed");
    for (i = 0; i < r->cs.np; i++) {
        const double *x = s->base.mesh->x + 3 * r->cs.pairs[i].slave;
        int p = 0;
        while (p + 1 < r->npads && i >= r->pad_first[p + 1]) p++;
        sq_csv_str(&c, s->pads[p].name);
        sq_csv_num(&c, (double)s->base.mesh->nlabel[r->cs.pairs[i].slave]);
        sq_csv_num(&c, x[0]);
        sq_csv_num(&c, x[1]);
        sq_csv_num(&c, x[2]);
        sq_csv_num(&c, r->cs.area[i]);
        sq_csv_num(&c, r->contact.pressure[i]);
        sq_csv_num(&c, r->contact.active[i]);
        sq_csv_endrow(&c);
    }
    rc = sq_path_join(path, sizeof path, dir, "pad_pressure.csv", err);
    if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
    sq_csv_free(&c);
    if (rc != SQ_OK) return rc;
    if ((rc = sq_path_join(path, sizeof path, dir, "pad_pressure.png", err)) != SQ_OK) return rc;
    if ((rc = pl_pad_maps(path, s, r, NULL, NULL, NULL, err)) != SQ_OK) return rc;
    { /* root locus: frequency and real part of every complex mode against mu */
        int tot = 0, q = 0;
        double *buf;
        rp_series a1, a2;
        rp_panel pl[2];
        for (i = 0; i < r->nmu; i++) tot += r->ncmodes[i];
        buf = sq_malloc(3 * (size_t)(tot ? tot : 1) * sizeof *buf);
        if (!buf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        for (i = 0; i < r->nmu; i++)
            for (k = 0; k < r->ncmodes[i]; k++, q++) {
                buf[q] = s->mu[i];
                buf[tot + q] = r->cmodes[i][k].freq_hz;
                buf[2 * tot + q] = r->cmodes[i][k].real_per_s;
            }
        a1 = (rp_series){"modes", buf, buf + tot, (size_t)tot, 1, "points pt 7 ps 0.8 palette", buf + 2 * tot};
        a2 = (rp_series){"modes", buf, buf + 2 * tot, (size_t)tot, 1, "points pt 7 ps 0.8", NULL};
        pl[0] = (rp_panel){"Root locus: frequency against mu (colour: real part)", "friction coefficient mu",
                           "frequency [Hz]", 0, &a1, 1, 0, 0, "real part [1/s]"};
        pl[1] = (rp_panel){"Real part (> 0: unstable)", "friction coefficient mu", "real part [1/s]", 0, &a2, 1, 1, 0, NULL};
        rc = sq_path_join(path, sizeof path, dir, "root_locus.png", err);
        if (rc == SQ_OK) rc = rp_plot(path, pl, 2, 1000, 900, err);
        sq_free(buf);
        if (rc != SQ_OK) return rc;
    }
    { /* VTU: the contact pressure on the pad nodes as a scalar (CPRESS, Abaqus's name, to colour
       * by; 0 off the pads) and as the traction p n beside it; the unstable complex modes */
        const fe_mesh *m = s->base.mesh;
        double *pf = sq_calloc((size_t)r->dofs->nfull, sizeof *pf), *cp = sq_calloc(3 * (size_t)m->nn, sizeof *cp);
        fe_vtu_field fl[4 * 16];
        char names[4 * 16][64];
        double *mag = NULL, *ph = NULL;
        int q, nf = 1;
        if (!pf || !cp) {
            sq_free(pf);
            sq_free(cp);
            return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        }
        memset(fl, 0, sizeof fl);
        for (q = 0; q < r->cs.np; q++) {
            cp[r->cs.pairs[q].slave] = r->contact.pressure[q];
            cp[m->nn + r->cs.pairs[q].slave] = r->cs.area[q];
            for (k = 0; k < 3; k++) pf[6 * r->cs.pairs[q].slave + k] = r->contact.pressure[q] * r->cs.pairs[q].n[k];
        }
        for (i = 0; i < s->npads; i++) /* which pad (1, 2, ...) a node is on, 0 off the pads */
            for (q = r->pad_first[i]; q < r->pad_first[i] + r->pad_np[i]; q++) cp[2 * (size_t)m->nn + r->cs.pairs[q].slave] = i + 1;
        /* a pad's mean pressure and Sq from these: sum A CPRESS / sum A over its nodes (the case's) */
        fl[0].name = "CPRESS";
        fl[0].scalar = cp;
        fl[1].name = "contact_traction_Pa";
        fl[1].u_full = pf;
        fl[2].name = "contact_area_m2";
        fl[2].scalar = cp + m->nn;
        fl[3].name = "pad";
        fl[3].scalar = cp + 2 * (size_t)m->nn;
        rc = sq_path_join(path, sizeof path, dir, "cea_pressure.vtu", err);
        if (rc == SQ_OK) rc = fe_vtu_write(path, m, r->dofs, fl, 4, err);
        sq_free(cp);
        memset(fl, 0, sizeof fl);
        /* each unstable mode: real and imaginary parts (vectors), the magnitude of the motion
         * |phi| = sqrt(sum_k |phi_k|^2) per node (a scalar) and each component's phase, deg */
        mag = sq_malloc(16 * (size_t)m->nn * sizeof *mag);
        ph = sq_calloc(16 * (size_t)r->dofs->nfull, sizeof *ph);
        if (!mag || !ph) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        for (i = 0; rc == SQ_OK && i < r->nmu; i++) {
            char fname[64];
            if (!r->shape[i] || r->nshape[i] == 0) continue;
            nf = 0;
            for (q = 0; q < r->nshape[i] && q < 16; q++) {
                const double *re = r->shape[i] + (size_t)q * 2 * r->dofs->nfull, *im = re + r->dofs->nfull;
                double *mq = mag + (size_t)q * (size_t)m->nn, *pq = ph + (size_t)q * (size_t)r->dofs->nfull;
                fe_int nd;
                for (nd = 0; nd < m->nn; nd++) {
                    double s2 = 0;
                    for (k = 0; k < 3; k++) {
                        size_t d = 6 * (size_t)nd + (size_t)k;
                        s2 += re[d] * re[d] + im[d] * im[d];
                        pq[d] = re[d] == 0 && im[d] == 0 ? 0 : atan2(im[d], re[d]) * (180 / SQ_PI);
                    }
                    mq[nd] = sqrt(s2);
                }
                snprintf(names[4 * q], sizeof names[0], "mode_%.0fHz_%+.0f_per_s_re", r->shape_freq[i][q], r->shape_real[i][q]);
                snprintf(names[4 * q + 1], sizeof names[0], "mode_%.0fHz_%+.0f_per_s_im", r->shape_freq[i][q], r->shape_real[i][q]);
                snprintf(names[4 * q + 2], sizeof names[0], "mode_%.0fHz_%+.0f_per_s_mag", r->shape_freq[i][q], r->shape_real[i][q]);
                snprintf(names[4 * q + 3], sizeof names[0], "mode_%.0fHz_%+.0f_per_s_phase_deg", r->shape_freq[i][q],
                         r->shape_real[i][q]);
                fl[nf].name = names[4 * q];
                fl[nf].scalar = NULL;
                fl[nf++].u_full = re;
                fl[nf].name = names[4 * q + 1];
                fl[nf].scalar = NULL;
                fl[nf++].u_full = im;
                fl[nf].name = names[4 * q + 2];
                fl[nf].u_full = NULL;
                fl[nf++].scalar = mq;
                fl[nf].name = names[4 * q + 3];
                fl[nf].scalar = NULL;
                fl[nf++].u_full = pq;
            }
            snprintf(fname, sizeof fname, "cea_modes_mu%.3f.vtu", s->mu[i]);
            rc = sq_path_join(path, sizeof path, dir, fname, err);
            if (rc == SQ_OK) rc = fe_vtu_write(path, m, r->dofs, fl, nf, err);
        }
        sq_free(pf);
        sq_free(mag);
        sq_free(ph);
        if (rc != SQ_OK) return rc;
    }
    if ((rc = paraview_script(dir, s, r, err)) != SQ_OK) return rc;
    if ((rc = pl_viewer_data(dir, s, r, err)) != SQ_OK) return rc;
    if (s->map && r->nmapband > 0) { /* the band's every mode over pressure and speed, the unstable coloured (seed 002 Figs. 8, 10) */
        double *x = sq_malloc(4 * (size_t)r->nmapband * sizeof *x);
        unsigned char *hot = sq_malloc((size_t)r->nmapband);
        rp_scatter3 sc;
        char title[160];
        int q;
        if (!x || !hot) {
            sq_free(x);
            sq_free(hot);
            return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        }
        sq_csv_init(&c, "mu,pressure_MPa,speed_kmh,freq_hz,real_per_s,damping_ratio,unstable");
        for (q = 0; q < r->nmapband; q++) {
            int col;
            hot[q] = r->mapband[q][5] < -1e-9; /* zeta < 0: growing (fe_cea_mode.unstable) */
            for (col = 0; col < 6; col++) sq_csv_num(&c, r->mapband[q][col]);
            sq_csv_num(&c, hot[q]);
            sq_csv_endrow(&c);
            x[q] = 10 * r->mapband[q][1]; /* bar */
            x[r->nmapband + q] = r->mapband[q][2];
            x[2 * (size_t)r->nmapband + q] = r->mapband[q][3];
            x[3 * (size_t)r->nmapband + q] = r->mapband[q][4];
        }
        rc = sq_path_join(path, sizeof path, dir, "stability_map_band.csv", err);
        if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
        sq_csv_free(&c);
        snprintf(title, sizeof title, "Modes %.0f-%.0f Hz over the map (every mu; coloured: unstable, by real part)",
                 s->map_band[0], s->map_band[1]);
        sc = (rp_scatter3){title, "brake pressure [bar]", "speed [km/h]", "frequency [Hz]", "Re(lambda) [1/s]",
                           x, x + r->nmapband, x + 2 * (size_t)r->nmapband, x + 3 * (size_t)r->nmapband, hot,
                           (size_t)r->nmapband};
        if (rc == SQ_OK) rc = sq_path_join(path, sizeof path, dir, "stability_map_band.png", err);
        if (rc == SQ_OK) rc = rp_scatter3_plot(path, &sc, 1, 1100, 850, err);
        sq_free(x);
        sq_free(hot);
        if (rc != SQ_OK) return rc;
    }
    if (r->nmap > 0) { /* stability map: unstable modes over mu, pressure, speed (seed 002 Fig. 8) */
        double *buf = sq_malloc(5 * (size_t)r->nmap * sizeof *buf);
        rp_series m1, m2, m3;
        rp_panel pl[3];
        int q;
        if (!buf) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        sq_csv_init(&c, "mu,pressure_MPa,speed_kmh,freq_hz,real_per_s,damping_ratio");
        for (q = 0; q < r->nmap; q++) {
            for (k = 0; k < 6; k++) sq_csv_num(&c, r->map[q][k]);
            sq_csv_endrow(&c);
            buf[q] = r->map[q][0];
            buf[r->nmap + q] = r->map[q][1];
            buf[2 * r->nmap + q] = r->map[q][2];
            buf[3 * r->nmap + q] = r->map[q][3];
            buf[4 * r->nmap + q] = r->map[q][5];
        }
        rc = sq_path_join(path, sizeof path, dir, "stability_map.csv", err);
        if (rc == SQ_OK) rc = sq_csv_write(&c, path, err);
        sq_csv_free(&c);
        if (rc == SQ_OK) {
            double *f = buf + 3 * r->nmap, *z = buf + 4 * r->nmap;
            m1 = (rp_series){"", buf, f, (size_t)r->nmap, 1, "points pt 7 ps 1 palette", z};
            m2 = (rp_series){"", buf + r->nmap, f, (size_t)r->nmap, 1, "points pt 7 ps 1 palette", z};
            m3 = (rp_series){"", buf + 2 * r->nmap, f, (size_t)r->nmap, 1, "points pt 7 ps 1 palette", z};
            pl[0] = (rp_panel){"Unstable modes against mu (colour: damping ratio)", "friction coefficient mu", "frequency [Hz]", 0, &m1, 1, 0, 0, "zeta"};
            pl[1] = (rp_panel){"against brake pressure", "brake pressure [MPa]", "frequency [Hz]", 0, &m2, 1, 0, 0, "zeta"};
            pl[2] = (rp_panel){"against vehicle speed", "speed [km/h]", "frequency [Hz]", 0, &m3, 1, 0, 0, "zeta"};
            rc = sq_path_join(path, sizeof path, dir, "stability_map.png", err);
            if (rc == SQ_OK) rc = rp_plot(path, pl, 3, 1000, 1300, err);
        }
        sq_free(buf);
    }
    return rc;
}

/* Every pad carries the clamp force (the pads' abutments and pins take the rest): warn when one
 * misses it by more than 1 %; and when the mode count, not f_max, ended the basis. */
