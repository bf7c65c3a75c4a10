/* test_inp.c: the deck reader and the DOF map on bad and odd input -- broken decks each with one
 * clear error at its line, control bytes and non-regular files refused, every allocation failure
 * reported, and a study's ties projected once giving the map a build projects itself. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/fe.h"
#include "fe/fe_impl.h"
#include "fe/fe_study.h"
#include "helpers.h"
#include "meshgen.h"

/* ---- broken decks ------------------------------------------------------------------------ */

struct bad_deck { const char *text, *expect; int modal, static_run; };

#define HEAD "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n5, 0, 0, 1\n6, 1, 0, 1\n7, 1, 1, 1\n8, 0, 1, 1\n"
#define MAT "*MATERIAL, NAME=STEEL\n*ELASTIC\n2e11, 0.3\n*DENSITY\n7800\n*SOLID SECTION, ELSET=E, MATERIAL=STEEL\n"

static const struct bad_deck decks[] = {
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*FROBNICATE\n", "deck.inp:18: keyword *FROBNICATE is not supported", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 9\n" MAT, "deck.inp:11: element 1: node 9 does not exist", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D6, ELSET=E\n1, 1, 2, 3, 4, 5, 6\n" MAT, "deck.inp:10: *ELEMENT type=C3D6 is not supported", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7\n" MAT, "deck.inp:11: element 1: C3D8 needs 8 nodes, the data gives 7", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 4, 3, 2, 5, 8, 7, 6\n" MAT, "deck.inp:11: element 1 (C3D8) has a non-positive Jacobian", 1, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*MATERIAL, NAME=STEEL\n*ELASTIC\n2e11, 0.3\n*SOLID SECTION, ELSET=E, MATERIAL=STEEL\n",
     "deck.inp:12: material STEEL has no *DENSITY (needed for modes; element 1)", 1, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*BOUNDARY\nNFIX, 1, 3\n", "deck.inp:19: *BOUNDARY: node set NFIX does not exist", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*MATERIAL, NAME=STEEL\n*ELASTIC\n2e11, 0.3\n*SOLID SECTION, ELSET=EX, MATERIAL=STEEL\n",
     "deck.inp:15: *SOLID SECTION: element set EX does not exist", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*ELASTIC\n-2e11, 0.3\n", "deck.inp:18: *ELASTIC outside a *MATERIAL", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*STEP\n*STATIC\n*END STEP\n", "deck.inp:18: *STEP: analysis steps are not read", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*INCLUDE, INPUT=missing.inp\n", "deck.inp:18: cannot open included file", 0, 0},
    {HEAD "9, 1, 2, 3, 4\n", "deck.inp:10: *NODE data: expected label, x, y[, z]; got 5 values", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT, "E: this part is not held", 0, 1},
    /* fuzz_inp's findings (issue 17): an empty data line returned the line reader's 1 as the
     * reader's status, a warning with no error, and the deck was taken as read */
    {"*COUPLING,CONSTRAINT NAME=p,REF NODE=9,SURFACE=O\n*DISTRIBUTING\n,\n", "deck.inp:3: *DISTRIBUTING: a data line without DOFs", 0, 0},
    {HEAD "*ELEMENT, TYPE=SPRING2, ELSET=S\n1, 1, 2\n*SPRING, ELSET=S\n1, 2\n3, 4\n", "deck.inp:14: *SPRING: expected the stiffness", 0, 0},
    /* fuzz_inp's slow unit (issue 17): a 90-million-member GENERATE range took 11 s */
    {HEAD "*NSET, NSET=N, GENERATE\n1, 90020099\n",
     "deck.inp:11: GENERATE: 90020099 members from 1 to 90020099 step 1, with the deck's earlier ranges more than 10000000", 0, 0},
    {HEAD "*NSET, NSET=N, GENERATE\n1, 6000000\n*NSET, NSET=M, GENERATE\n1, 6000000\n",
     "deck.inp:13: GENERATE: 6000000 members from 1 to 6000000 step 1, with the deck's earlier ranges more than 10000000", 0, 0},
    /* *DAMPING, STRUCTURAL= (issue 18): a loss factor in [0, 1], inside a *MATERIAL */
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*MATERIAL, NAME=STEEL\n*DAMPING, STRUCTURAL=1.5\n",
     "deck.inp:13: *DAMPING, STRUCTURAL=1.5: expected a loss factor in [0, 1]", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*MATERIAL, NAME=STEEL\n*DAMPING, ALPHA=3\n",
     "deck.inp:13: *DAMPING: parameter ALPHA is not supported (supported: STRUCTURAL)", 0, 0},
    {HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT "*DAMPING, STRUCTURAL=0.01\n",
     "deck.inp:18: *DAMPING outside a *MATERIAL", 0, 0},
};

Test(fe_input, broken_decks_give_one_clear_error)
{
    size_t i;
    for (i = 0; i < sizeof decks / sizeof decks[0]; i++) {
        char dbuf[1024], msg[1200];
        const char *dir = th_tmpdir("deck", dbuf);
        const char *path = th_write(dir, "deck.inp", decks[i].text);
        char p2[1200];
        fe_mesh *m = NULL;
        sq_error e;
        int rc;
        snprintf(p2, sizeof p2, "%s", path);
        sq_error_clear(&e);
        rc = fe_mesh_read_inp(p2, &m, &e);
        if (rc == SQ_OK && (decks[i].modal || decks[i].static_run)) {
            fe_dofmap *map = NULL;
            rc = fe_dofmap_build(m, NULL, 0, &map, &e);
            if (rc == SQ_OK && decks[i].modal) {
                fe_system sys;
                rc = fe_assemble(m, map, 1, NULL, &sys, NULL, &e);
                if (rc == SQ_OK) fe_system_free(&sys);
            } else if (rc == SQ_OK) {
                fe_static_result r;
                rc = fe_static_solve(m, map, NULL, &r, NULL, &e);
                if (rc == SQ_OK) fe_static_result_free(&r);
            }
            fe_dofmap_free(&map);
        }
        cr_expect(rc < 0, "deck %zu accepted", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, decks[i].expect) != NULL, "deck %zu:\n  got      %s\n  expected %s", i, msg, decks[i].expect);
        fe_mesh_free(&m);
    }
}

/* Input that is not text, or not a file (issue 17's reproducers): a NUL or other control byte in
 * a line is an error at its line and column (it used to drop the line: 5.64 instead of 5.89 kg);
 * an *INCLUDE of /dev/zero (it never ended), of a directory (it read as empty) and a directory as
 * the deck are I/O errors (exit 3) naming the file. */
static int read_deck_bytes(const char *dir, const char *bytes, size_t n, sq_error *e)
{
    char path[1200];
    fe_mesh *m = NULL;
    FILE *f;
    int rc;
    snprintf(path, sizeof path, "%s/deck.inp", dir);
    cr_assert((f = fopen(path, "wb")) != NULL);
    cr_assert_eq(fwrite(bytes, 1, n, f), n);
    fclose(f);
    sq_error_clear(e);
    rc = fe_mesh_read_inp(path, &m, e);
    fe_mesh_free(&m);
    return rc;
}

Test(fe_input, control_bytes_and_non_regular_files_are_refused)
{
    static const char deck[] = HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8\n" MAT;
    const char *cases[][2] = {{"\0", "deck.inp:11:1: control byte 0x00"},
                              {"1, 1, 2,\0 3", "deck.inp:11:9: control byte 0x00"},
                              {"1, 1,\x01 2", "deck.inp:11:6: control byte 0x01"}};
    char dbuf[1024], msg[1200], text[2048];
    const char *dir = th_tmpdir("ctl", dbuf);
    size_t head = strlen(HEAD "*ELEMENT, TYPE=C3D8, ELSET=E\n"), i;
    const size_t lens[] = {1, 11, 8};
    fe_mesh *m = NULL;
    sq_error e;
    for (i = 0; i < 3; i++) { /* the control byte put in front of (or inside) the element line */
        size_t n = 0;
        memcpy(text, deck, head), n = head;
        memcpy(text + n, cases[i][0], lens[i]), n += lens[i];
        memcpy(text + n, deck + head, strlen(deck) - head), n += strlen(deck) - head;
        cr_expect_eq(read_deck_bytes(dir, text, n, &e), SQ_ERR_INPUT, "case %zu", i);
        sq_error_format(&e, msg, sizeof msg);
        cr_expect(strstr(msg, cases[i][1]) != NULL, "case %zu: %s", i, msg);
    }
    cr_assert_eq(read_deck_bytes(dir, deck, strlen(deck), &e), SQ_OK, "the clean deck reads");
    snprintf(text, sizeof text, "%s*INCLUDE, INPUT=/dev/zero\n", deck);
    cr_expect_eq(read_deck_bytes(dir, text, strlen(text), &e), SQ_ERR_IO);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "deck.inp:18: cannot open included file /dev/zero: not a regular file") != NULL, "%s", msg);
    snprintf(text, sizeof text, "%s*INCLUDE, INPUT=.\n", deck); /* the deck's own directory */
    cr_expect_eq(read_deck_bytes(dir, text, strlen(text), &e), SQ_ERR_IO);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "it is a directory") != NULL, "%s", msg);
    sq_error_clear(&e);
    cr_expect_eq(fe_mesh_read_inp(dir, &m, &e), SQ_ERR_IO);
    sq_error_format(&e, msg, sizeof msg);
    cr_expect(strstr(msg, "cannot open: it is a directory") != NULL, "%s", msg);
    fe_mesh_free(&m);
}

/* Every allocation of reading a deck, building its DOF map and solving it statically can fail:
 * each failure is reported as SQ_ERR_NOMEM (or the error of the step it broke) without a crash or
 * a leak (LeakSanitizer). */
Test(fe_input, every_allocation_failure_is_reported, .timeout = 120)
{
    char dbuf[1024], path[1200];
    const char *dir = th_tmpdir("oom", dbuf);
    mg_spec s = {"C3D8", {2, 1, 1}, 0, 1.0, 0.5, 0.5, 2.0e11, 0.3, 7800, 0};
    FILE *f;
    long k;
    int ok = 0;
    snprintf(path, sizeof path, "%s/mesh.inp", dir);
    f = fopen(path, "w");
    cr_assert_not_null(f);
    mg_write(f, &s);
    fputs("*BOUNDARY\nNX0, 1, 3\n", f);
    fclose(f);
    for (k = 0; k < 2000 && !ok; k++) {
        fe_mesh *m = NULL;
        fe_dofmap *map = NULL;
        fe_static_result r;
        sq_error e;
        int rc;
        sq_error_clear(&e);
        sq_alloc_fail_after(k);
        rc = fe_mesh_read_inp(path, &m, &e);
        if (rc == SQ_OK) rc = fe_dofmap_build(m, NULL, 0, &map, &e);
        if (rc == SQ_OK) {
            rc = fe_static_solve(m, map, NULL, &r, NULL, &e);
            if (rc == SQ_OK) fe_static_result_free(&r);
        }
        sq_alloc_fail_after(-1);
        if (rc == SQ_OK) ok = 1;
        else cr_expect(rc == SQ_ERR_NOMEM, "allocation %ld: status %d (%s)", k, rc, e.what);
        fe_dofmap_free(&map);
        fe_mesh_free(&m);
    }
    cr_expect(ok, "never succeeded");
}

/* A study projects its mesh's ties once (fe_mesh_prepare_ties) for the static steps of every
 * case; the DOF map must be the one a build that projects them itself gives, entry for entry:
 * the coarse corner (its ties: pads to backplates, the clamp joints, the hat to the disc), and a
 * tie whose slave surface lies outside the tolerance refused with the same message either way. */
Test(fe_input, the_prepared_ties_give_the_same_dof_map)
{
    fe_mesh *m = NULL;
    fe_dofmap *a = NULL, *b = NULL;
    sq_error e;
    char msg[1024], dbuf[1024], m1[1024], m2[1024];
    fe_int i;
    int k, rc1, rc2;
    const char *dir, *path;
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_read_inp("data/meshes/corner_coarse.inp", &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    fe_mesh_to_si(m, FE_UNITS_SI);
    cr_assert_gt(m->ntie, 2, "the corner has %d ties", m->ntie);
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &a, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(fe_mesh_prepare_ties(m, &e), SQ_OK);
    for (k = 0; k < m->ntie; k++) cr_assert_not_null(m->tie[k].proj);
    cr_assert_eq(fe_dofmap_build(m, NULL, 0, &b, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    cr_assert_eq(a->nfree, b->nfree);
    cr_assert_eq(a->ptr[a->nfull], b->ptr[b->nfull]);
    for (i = 0; i <= a->nfull; i++) cr_assert_eq(a->ptr[i], b->ptr[i], "ptr[%ld]", (long)i);
    for (i = 0; i < a->ptr[a->nfull]; i++) {
        cr_assert_eq(a->col[i], b->col[i], "col[%ld]", (long)i);
        cr_assert_eq(a->coef[i], b->coef[i], "coef[%ld]: %.17g against %.17g", (long)i, a->coef[i], b->coef[i]);
    }
    for (i = 0; i < a->nfull; i++) cr_assert_eq(a->kind[i], b->kind[i], "kind[%ld]", (long)i);
    fe_dofmap_free(&a);
    fe_dofmap_free(&b);
    fe_mesh_free(&m);
    /* two unit cubes 2 m apart: the tie's slave face is not within 5 % of the master's size */
    dir = th_tmpdir("tie", dbuf);
    path = th_write(dir, "deck.inp",
                    HEAD "9, 0, 0, 3\n10, 1, 0, 3\n11, 1, 1, 3\n12, 0, 1, 3\n13, 0, 0, 4\n14, 1, 0, 4\n15, 1, 1, 4\n16, 0, 1, 4\n"
                    "*ELEMENT, TYPE=C3D8, ELSET=E1\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*ELEMENT, TYPE=C3D8, ELSET=E2\n"
                    "2, 9, 10, 11, 12, 13, 14, 15, 16\n*ELSET, ELSET=E\nE1, E2\n" MAT
                    "*SURFACE, NAME=SA\nE1, S2\n*SURFACE, NAME=SB\nE2, S1\n*TIE, NAME=T\nSB, SA\n");
    cr_assert_eq(fe_mesh_read_inp(path, &m, &e), SQ_OK, "%s", sq_error_format(&e, msg, sizeof msg));
    rc1 = fe_dofmap_build(m, NULL, 0, &a, &e);
    sq_error_format(&e, m1, sizeof m1);
    sq_error_clear(&e);
    cr_assert_eq(fe_mesh_prepare_ties(m, &e), SQ_OK);
    rc2 = fe_dofmap_build(m, NULL, 0, &b, &e);
    sq_error_format(&e, m2, sizeof m2);
    cr_expect(rc1 < 0 && rc2 < 0, "the far tie accepted (%d, %d)", rc1, rc2);
    cr_expect(strstr(m1, "*TIE T: no slave node of SB lies within 0.05 of SA") != NULL, "%s", m1);
    cr_expect_str_eq(m1, m2);
    fe_dofmap_free(&a);
    fe_dofmap_free(&b);
    fe_mesh_free(&m);
}
