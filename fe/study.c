/* study.c: the FE study config (mesh, units, modes, boundary conditions, condensation) and the
 * modes / condense runs behind `squeal modes` and `squeal condense`. */
#include "fe.h"
#include "fe_study.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

static const char *const unit_names[] = {"SI", "mm-N-t-s", NULL};

#define S(f) offsetof(fe_study, f)
#define B(f) offsetof(fe_study_bc, f)

static const sq_key bc_keys[] = {
    {"nset", SQ_T_STR, "", 0, 0, SQ_REQ, B(nset), 0, 0, 0, NULL, NULL, NULL, "node set of the mesh"},
    {"dofs", SQ_T_VEC, "-", 1, 6, SQ_REQ, B(dofs), B(ndofs), 1, 2, NULL, NULL, NULL,
     "[first, last] DOF (1..6) or [dof]"},
    {"value", SQ_T_NUM, "mesh units", -1e9, 1e9, 0, B(value), 0, 0, 0, "0", NULL, NULL,
     "prescribed value (length in the mesh's unit, or rad)"},
};
const sq_schema fe_study_bc_schema = {"boundary", bc_keys, sizeof bc_keys / sizeof bc_keys[0],
                                     sizeof(fe_study_bc), NULL};

static const sq_key keys[] = {
    {"mesh.inp", SQ_T_STR, "", 0, 0, SQ_REQ, S(inp), 0, 0, 0, NULL, NULL, NULL,
     ".inp file, relative to the config file"},
    {"mesh.units", SQ_T_ENUM, "", 0, 0, 0, S(units), 0, 0, 0, "SI", unit_names, NULL,
     "SI, or mm-N-t-s (mm, N, t, s, MPa)"},
    {"modes.count", SQ_T_INT, "-", 1, 5000, 0, S(modes.count), 0, 0, 0, "20", NULL, NULL,
     "number of modes (an upper bound with f_max_hz)"},
    {"modes.f_min_hz", SQ_T_NUM, "Hz", 0, 1e7, 0, S(modes.f_min_hz), 0, 0, 0, "0", NULL, NULL,
     "drop modes below"},
    {"modes.f_max_hz", SQ_T_NUM, "Hz", 0, 1e7, 0, S(modes.f_max_hz), 0, 0, 0, "0", NULL, NULL,
     "drop modes above (0: no limit)"},
    {"modes.shift_hz", SQ_T_NUM, "Hz", 1e-6, 1e6, 0, S(modes.shift_hz), 0, 0, 0, "1", NULL, NULL,
     "shift sigma = -(2 pi shift)^2 of the Lanczos iteration (handles free-free models)"},
    {"modes.max_memory_gb", SQ_T_NUM, "GB", 0, 1e6, 0, S(modes.max_memory_gb), 0, 0, 0, "0", NULL, NULL,
     "the Lanczos vectors' budget: more is an error before they are allocated (0: half of this machine's memory)"},
    {"modes.count_check", SQ_T_BOOL, "", 0, 0, 0, S(modes.count_check), 0, 0, 0, "true", NULL, NULL,
     "prove the modes complete: the inertia of K - w^2 M (Sylvester, a Sturm count) against the modes found below w"},
    {"modes.method", SQ_T_ENUM, "", 0, 0, 0, S(modes.method), 0, 0, 0, "block", (const char *const[]){"block", "arpack", NULL}, NULL,
     "the eigensolver: block (block shift-invert Lanczos with thick restarts, modes.block columns solved together) "
     "or arpack (ARPACK's single-vector shift-invert Lanczos)"},
    {"modes.block", SQ_T_INT, "-", 0, 64, 0, S(modes.block), 0, 0, 0, "0", NULL, NULL,
     "block Lanczos: the columns solved through the factor together (0: a twelfth of the modes, 4 to 16)"},
    {"modes.arpack_max_restarts", SQ_T_INT, "-", 1, 100000, 0, S(modes.max_restarts), 0, 0, 0, "1000", NULL, NULL,
     "the eigensolver's restarts at most (ARPACK's implicit, block Lanczos' thick; fewer modes converged: a warning)"},
    {"boundary", SQ_T_LIST, "", 0, 0, 0, S(bcs), S(nbc), 0, 1000, NULL, NULL, &fe_study_bc_schema,
     "boundary conditions added to the .inp's"},
    {"condense.couplings", SQ_T_STR, "", 0, 0, 0, S(couplings), 0, 0, 0, NULL, NULL, NULL,
     "comma-separated CONSTRAINT NAMEs of the kinematic couplings to condense onto"},
    {"condense.free_free", SQ_T_BOOL, "", 0, 0, 0, S(free_free), 0, 0, 0, "false", NULL, NULL,
     "the part has no supports (its six rigid-body motions cost no energy), as a knuckle "
     "condensed onto its connection points; false: a condensation whose part moves freely is an error"},
    {"condense.file", SQ_T_STR, "", 0, 0, 0, S(condensed_file), 0, 0, 0, "condensed.txt", NULL,
     NULL, "output file name (in --out DIR)"},
    {"output.vtu", SQ_T_BOOL, "", 0, 0, 0, S(vtu), 0, 0, 0, "true", NULL, NULL,
     "write VTU files of the mesh and modes with --out"},
    {"output.vtu_modes", SQ_T_INT, "-", 0, 5000, 0, S(vtu_modes), 0, 0, 0, "10", NULL, NULL,
     "how many mode shapes go to VTU"},
};

const sq_schema fe_study_schema = {"fe study", keys, sizeof keys / sizeof keys[0], sizeof(fe_study), NULL};

void fe_study_free(fe_study *s)
{
    sq_schema_free(&fe_study_schema, s);
    fe_mesh_free(&s->mesh);
}

int fe_study_resolve(fe_study *s, const char *path, const sq_doc *doc, sq_error *err)
{
    int rc = SQ_OK, i;
    { /* mesh path relative to the config */
        const char *slash = strrchr(path, '/');
        if (s->inp[0] == '/' || !slash)
            snprintf(s->inp_path, sizeof s->inp_path, "%s", s->inp);
        else
            snprintf(s->inp_path, sizeof s->inp_path, "%.*s/%s", (int)(slash - path), path, s->inp);
    }
    for (i = 0; i < s->nbc; i++) {
        fe_study_bc *b = &s->bcs[i];
        int last = b->ndofs == 2 ? (int)b->dofs[1] : (int)b->dofs[0];
        if (b->dofs[0] != floor(b->dofs[0]) || last < (int)b->dofs[0]) {
            char p[64];
            snprintf(p, sizeof p, "boundary.%d.dofs", i);
            rc = sq_doc_error(doc, err, p, NULL, "[first, last] integers with first <= last", NULL);
            return rc;
        }
    }
    if ((rc = s->deck_text ? fe_mesh_read_inp_text(s->deck_name, s->deck_text, &s->mesh, err)
                           : fe_mesh_read_inp(s->inp_path, &s->mesh, err)) != SQ_OK)
        return rc;
    fe_mesh_to_si(s->mesh, (fe_units)s->units);
    for (i = 0; i < s->nbc; i++) {
        fe_study_bc *b = &s->bcs[i];
        fe_bc_extra *x = &s->extra[i];
        if (!fe_mesh_nset(s->mesh, b->nset)) {
            char p[64];
            snprintf(p, sizeof p, "boundary.%d.nset", i);
            rc = sq_doc_error(doc, err, p, b->nset, "a node set of the mesh", NULL);
            return rc;
        }
        x->nset = b->nset;
        x->node_label = -1;
        x->first = (int)b->dofs[0];
        x->last = b->ndofs == 2 ? (int)b->dofs[1] : x->first;
        x->value = b->value * (s->units == FE_UNITS_MM_N_T_S && x->first <= 3 ? 1e-3 : 1.0);
    }
    return rc;
}

int fe_study_load(const char *path, const char *const *sets, int nsets, fe_study *s, sq_error *err)
{
    sq_doc *doc = NULL;
    int rc, i;
    memset(s, 0, sizeof *s);
    if ((rc = sq_doc_load_file(path, &doc, err)) != SQ_OK) return rc;
    for (i = 0; i < nsets; i++)
        if ((rc = sq_doc_override(doc, &fe_study_schema, sets[i], err)) != SQ_OK) goto done;
    if ((rc = sq_schema_fill(&fe_study_schema, sq_doc_root(doc), "", s, err)) != SQ_OK) goto done;
    rc = fe_study_resolve(s, path, doc, err);
done:
    sq_doc_free(&doc);
    if (rc != SQ_OK) fe_study_free(s);
    return rc;
}

int fe_study_condense(const fe_study *s, const char *config_path, const char *path, br_condensed *c,
                      const sq_progress *prog, sq_error *err)
{
    char names[64][80];
    const char *list[64];
    const char *p = s->couplings;
    double *krr;
    int rc, n = 0;
    if (!p || !*p)
        return sq_error_set(err, SQ_ERR_INPUT, config_path, 0, 0, "condense.couplings", NULL,
                            "the coupling names to condense onto", NULL);
    while (*p && n < 64) { /* the comma-separated names */
        size_t len;
        while (*p == ' ' || *p == ',') p++;
        len = strcspn(p, ",");
        while (len && p[len - 1] == ' ') len--;
        if (len) {
            snprintf(names[n], sizeof names[n], "%.*s", (int)len, p);
            list[n] = names[n];
            n++;
        }
        p += strcspn(p, ",");
    }
    if (!(krr = sq_malloc((size_t)(n > 0 ? 6 * n : 1) * sizeof *krr)))
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if ((rc = fe_condense(s->mesh, list, n, s->extra, s->nbc, c, krr, prog, err)) != SQ_OK) { sq_free(krr); return rc; }
    /* what was condensed is a part's stiffness: symmetric, semi-definite, rigid-body null space;
     * free (six motions without energy) only when the config says so, and then with something
     * left (a free part on one node has no stiffness at all) */
    {
        int nzero = 0;
        rc = br_condensed_check(c, s->inp_path, krr, &nzero, err);
        sq_free(krr);
        if (rc != SQ_OK) return rc;
        if (nzero == 6 && !s->free_free)
            return sq_error_set(err, SQ_ERR_INPUT, config_path, 0, 0, "condense.free_free", "false",
                                "true for a free part, or supports in `boundary` or the mesh",
                                "the part has no supports: all six rigid-body motions of the "
                                "condensed nodes cost no energy");
        if (nzero == 6 && c->nref == 1)
            return sq_error_set(err, SQ_ERR_INPUT, config_path, 0, 0, "condense.couplings", s->couplings,
                                "two or more couplings for a free part",
                                "a free part condensed onto one node has no stiffness left (every "
                                "motion of one node is a rigid-body motion)");
        if (nzero != 6 && s->free_free)
            return sq_error_set(err, SQ_ERR_INPUT, config_path, 0, 0, "condense.free_free", "true",
                                "false (the part is supported)",
                                "the part is held: %d of its six rigid-body motions cost no energy",
                                nzero);
    }
    return br_condensed_write(path, c, s->inp_path, err);
}
