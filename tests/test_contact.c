/* test_contact.c: penalty node-to-surface contact -- a block pressed on a block: uniform pressure
 * equal to the applied one (matching meshes), force balance to rounding (non-matching meshes),
 * Sq of a uniform field ~ 0, and the error when the contact cannot carry the part. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fe/fe.h"
#include "helpers.h"

/* Two C3D8 blocks on [0,1]^2: bottom z in [0, 0.5] (n x n x 2 cells), top z in [0.5 + gap, 1 + gap]
 * (m x m x 2 cells), separate nodes; symmetry rollers on x = 0 and y = 0, bottom held in z. */
static int top_held_at_top; /* the top block's x roller only on its top face (friction test) */

static fe_mesh *blocks(int n, int mm, double gap)
{
    static char text[1 << 18];
    char dbuf[1024], msg[1024];
    size_t k = 0;
    int b, i, j, l, e = 0;
    const char *dir = th_tmpdir("blocks", dbuf), *path;
    fe_mesh *m = NULL;
    sq_error er;
    int base[2] = {0, 100000};
    k += (size_t)snprintf(text + k, sizeof text - k, "*NODE\n");
    for (b = 0; b < 2; b++) {
        int c = b ? mm : n;
        double z0 = b ? 0.5 + gap : 0;
        for (l = 0; l <= 2; l++)
            for (j = 0; j <= c; j++)
                for (i = 0; i <= c; i++)
                    k += (size_t)snprintf(text + k, sizeof text - k, "%d, %.15g, %.15g, %.15g\n",
                                          base[b] + (l * (c + 1) + j) * (c + 1) + i + 1, (double)i / c,
                                          (double)j / c, z0 + 0.25 * l);
    }
    for (b = 0; b < 2; b++) {
        int c = b ? mm : n;
        k += (size_t)snprintf(text + k, sizeof text - k, "*ELEMENT, TYPE=C3D8, ELSET=%s\n", b ? "ETOP" : "EBOT");
        for (l = 0; l < 2; l++)
            for (j = 0; j < c; j++)
                for (i = 0; i < c; i++) {
#define ND(ii, jj, ll) (base[b] + ((ll) * (c + 1) + (jj)) * (c + 1) + (ii) + 1)
                    k += (size_t)snprintf(text + k, sizeof text - k, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n",
                                          ++e + b * 100000, ND(i, j, l), ND(i + 1, j, l), ND(i + 1, j + 1, l),
                                          ND(i, j + 1, l), ND(i, j, l + 1), ND(i + 1, j, l + 1),
                                          ND(i + 1, j + 1, l + 1), ND(i, j + 1, l + 1));
                }
        /* faces: the bottom block's top layer S2, the top block's bottom layer S1 and top layer S2 */
        k += (size_t)snprintf(text + k, sizeof text - k, "*ELSET, ELSET=%s\n", b ? "ETOP_LOW" : "EBOT_UP");
        for (j = 0; j < c * c; j++)
            k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", b * 100000 + (b ? 0 : c * c) + j + 1 + (b ? e - 2 * c * c : e - 2 * c * c));
        if (b) {
            k += (size_t)snprintf(text + k, sizeof text - k, "*ELSET, ELSET=ETOP_UP\n");
            for (j = 0; j < c * c; j++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", 100000 + e - c * c + j + 1);
        }
#undef ND
    }
    k += (size_t)snprintf(text + k, sizeof text - k,
                          "*SURFACE, NAME=SMASTER\nEBOT_UP, S2\n*SURFACE, NAME=SSLAVE\nETOP_LOW, S1\n"
                          "*SURFACE, NAME=SPRESS\nETOP_UP, S2\n"
                          "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.0e11, 0.3\n*DENSITY\n7800\n"
                          "*SOLID SECTION, ELSET=EBOT, MATERIAL=STEEL\n*SOLID SECTION, ELSET=ETOP, MATERIAL=STEEL\n");
    /* rollers by coordinates */
    k += (size_t)snprintf(text + k, sizeof text - k, "*NSET, NSET=NX0\n");
    for (b = 0; b < 2; b++) {
        int c = b ? mm : n;
        for (l = b && top_held_at_top ? 2 : 0; l <= 2; l++)
            for (j = 0; j <= c; j++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", base[b] + (l * (c + 1) + j) * (c + 1) + 1);
    }
    k += (size_t)snprintf(text + k, sizeof text - k, "*NSET, NSET=NY0\n");
    for (b = 0; b < 2; b++) {
        int c = b ? mm : n;
        for (l = 0; l <= 2; l++)
            for (i = 0; i <= c; i++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", base[b] + (l * (c + 1)) * (c + 1) + i + 1);
    }
    k += (size_t)snprintf(text + k, sizeof text - k, "*NSET, NSET=NZ0\n");
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) k += (size_t)snprintf(text + k, sizeof text - k, "%d\n", j * (n + 1) + i + 1);
    k += (size_t)snprintf(text + k, sizeof text - k, "*BOUNDARY\nNX0, 1, 1\nNY0, 2, 2\nNZ0, 3, 3\n");
    path = th_write(dir, "blocks.inp", text);
    sq_error_clear(&er);
    cr_assert_eq(fe_mesh_read_inp(path, &m, &er), SQ_OK, "%s", sq_error_format(&er, msg, sizeof msg));
    return m;
}

static int press(fe_mesh *m, double p, fe_contact_set *cs, fe_contact_result *r, fe_pressure_stats *st, sq_error *e)
{
    fe_dofmap *map = NULL;
    double *f;
    int rc;
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "SPRESS"), p, f, NULL), SQ_OK);
    cr_assert_eq(fe_contact_build(m, fe_mesh_surface(m, "SSLAVE"), fe_mesh_surface(m, "SMASTER"), 1e14,
                                  0.01, NULL, NULL, cs, NULL), SQ_OK);
    rc = fe_contact_solve(m, map, cs, f, 0, r, NULL, e);
    if (rc == SQ_OK) fe_contact_stats(m, cs, r, st);
    sq_free(f);
    fe_dofmap_free(&map);
    return rc;
}

Test(contact, matching_blocks_carry_the_applied_pressure_uniformly)
{
    fe_mesh *m = blocks(3, 3, 0);
    fe_contact_set cs;
    fe_contact_result r;
    fe_pressure_stats st;
    const double p = 1.0e6;
    cr_assert_eq(press(m, p, &cs, &r, &st, NULL), SQ_OK);
    cr_expect_eq(r.nactive, 16, "all 16 interface nodes closed");
    cr_expect(fabs(st.normal_force - p) < 1e-9 * p, "force %.10g vs %.10g", st.normal_force, p);
    cr_expect(fabs(st.mean_pressure - p) < 1e-9 * p);
    cr_expect(st.sq < 1e-6 * p, "Sq of a uniform field: %g Pa", st.sq);
    cr_expect(fabs(st.contact_ratio - 1) < 1e-12);
    cr_expect(fabs(st.centre[0] - 0.5) < 1e-9 && fabs(st.centre[1] - 0.5) < 1e-9);
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
    fe_mesh_free(&m);
}

Test(contact, non_matching_blocks_balance_the_load)
{
    fe_mesh *m = blocks(4, 3, 0);
    fe_contact_set cs;
    fe_contact_result r;
    fe_pressure_stats st;
    const double p = 2.5e6;
    cr_assert_eq(press(m, p, &cs, &r, &st, NULL), SQ_OK);
    cr_expect(fabs(st.normal_force - p) < 1e-6 * p, "force %.10g vs %.10g (0.5 %% required)", st.normal_force, p);
    cr_expect(st.sq < 0.2 * p, "Sq %g", st.sq);
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
    fe_mesh_free(&m);
}

Test(contact, a_contact_that_never_closes_is_an_error)
{
    fe_mesh *m = blocks(3, 3, 0.002);
    fe_contact_set cs;
    fe_contact_result r;
    fe_pressure_stats st;
    sq_error e;
    char msg[1024];
    sq_error_clear(&e);
    cr_expect_lt(press(m, 0.0, &cs, &r, &st, &e), 0);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "contact points closed") != NULL || strstr(msg, "never closes") != NULL, "%s", msg);
    fe_contact_set_free(&cs);
    fe_mesh_free(&m);
}

/* Steady sliding friction in the static step: a block pressed on a block, the lower one dragging
 * the upper along +x with mu N, the upper held in x only on its top face (0.5 above the contact).
 * Soft contact springs (Winkler foundation, 1e9 Pa/m against blocks 2e11 Pa / 0.5 m: 0.25 %
 * of the compliance) and a rigid-looking block: moment balance puts the centre of pressure at
 * -mu h from the middle (towards the entry edge); the normal force is unchanged. */
Test(contact, sliding_friction_moves_the_centre_of_pressure_by_mu_h)
{
    const double mu = 0.2, h = 0.5, p = 1e5;
    const double ap[3] = {0.5, 0.5, -1e8}, ax[3] = {0, 1, 0}; /* t = +x to 1e-8 */
    fe_mesh *m;
    fe_dofmap *map = NULL;
    fe_contact_set cs;
    fe_contact_result r;
    fe_pressure_stats st;
    double *f;
    sq_error e;
    char msg[512];
    int i;
    top_held_at_top = 1;
    m = blocks(8, 8, 0.0);
    top_held_at_top = 0;
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &map, NULL), SQ_OK);
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    cr_assert_eq(fe_surface_pressure(m, fe_mesh_surface(m, "SPRESS"), p, f, NULL), SQ_OK);
    cr_assert_eq(fe_contact_build(m, fe_mesh_surface(m, "SSLAVE"), fe_mesh_surface(m, "SMASTER"), 1e9, 0.01, ap, ax,
                                  &cs, NULL), SQ_OK);
    for (i = 0; i < cs.np; i++) cr_assert(cs.pairs[i].t[0] > 0.999, "sliding direction %g", cs.pairs[i].t[0]);
    cs.mu = mu;
    sq_error_clear(&e);
    cr_assert_eq(fe_contact_solve(m, map, &cs, f, 0, &r, NULL, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_contact_stats(m, &cs, &r, &st);
    cr_expect_eq(r.nactive, cs.np, "the block lifts off (%d of %d closed)", r.nactive, cs.np);
    cr_expect(fabs(st.normal_force - p) < 1e-7 * p, "normal force %.12g N", st.normal_force);
    cr_expect(fabs((st.centre[0] - 0.5) - (-mu * h)) < 0.01 * mu * h, "centre of pressure x %.6g, expected %.6g",
              st.centre[0], 0.5 - mu * h);
    cr_expect(fabs(st.centre[1] - 0.5) < 1e-3, "centre of pressure y %.6g", st.centre[1]); /* no load across */
    fe_contact_result_free(&r);
    fe_contact_set_free(&cs);
    sq_free(f);
    fe_dofmap_free(&map);
    fe_mesh_free(&m);
}
