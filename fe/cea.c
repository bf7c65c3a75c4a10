/* cea.c: friction linearisation of closed contact points and the complex eigenvalue analysis on
 * the real modes (seed 002 eq. 3-5): modal friction stiffness, friction damping from the slope of
 * mu(v), modal damping, state-space eigenproblem through LAPACK. */
#include "fe.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Contact DOFs of a pair (full DOF numbers, translations) and the coefficients of b (gap
 * gradient) and of the direction vector v (n or t) on them: returns the count (<= 3 (1 + nm)). */
static int pair_vectors(const fe_contact_pair *p, const double *v, fe_int *dof, double *b, double *a)
{
    int k = 0, j, d;
    for (d = 0; d < 3; d++, k++) {
        dof[k] = 6 * p->slave + d;
        b[k] = p->n[d];
        a[k] = v[d];
    }
    for (j = 0; j < p->nm; j++)
        for (d = 0; d < 3; d++, k++) {
            dof[k] = 6 * p->master[j] + d;
            b[k] = -p->w[j] * p->n[d];
            a[k] = -p->w[j] * v[d];
        }
    return k;
}

/* One entry of a pair's stiffness on the free DOFs (upper triangle). */
typedef struct pair_ent {
    fe_int r, c;
    double v;
} pair_ent;

/* The entries K_ab += T_ia (k b_i b_j) T_jb of every pair over its DOFs (kn along n, kt across
 * the sliding direction, ks along t), or with pattern_only every pair's whole DOF block as zeros,
 * into *e (*ne of them; the caller frees). */
static int pair_entries(const fe_dofmap *map, const fe_contact_pair *p, int np, int pattern_only, pair_ent **ep,
                        size_t *nep, sq_error *err)
{
    pair_ent *e = NULL;
    size_t ne = 0, cap = 0;
    int i, a, b;
    for (i = 0; i < np; i++) {
        fe_int dof[3 * (FE_MAX_MASTER + 1)];
        double bv[3 * (FE_MAX_MASTER + 1)], av[3 * (FE_MAX_MASTER + 1)], dirs[3][3], kd[3];
        int nd = 0, nk = 1, d;
        memcpy(dirs[0], p[i].n, sizeof dirs[0]);
        kd[0] = p[i].kn;
        if (pattern_only) {
            /* one pass over the pair's DOF block: what any direction and stiffness can fill */
        } else if (p[i].kt > 0) { /* across the sliding direction: b = n x t */
            double len;
            sq_v3_cross(p[i].n, p[i].t, dirs[nk]);
            len = sq_v3_norm(dirs[nk]);
            if (len > 0) {
                for (d = 0; d < 3; d++) dirs[nk][d] /= len;
                kd[nk++] = p[i].kt;
            }
        }
        if (!pattern_only && p[i].ks > 0 && sq_v3_norm(p[i].t) > 0) { /* along it: a sticking joint */
            memcpy(dirs[nk], p[i].t, sizeof dirs[nk]);
            kd[nk++] = p[i].ks;
        }
        for (d = 0; d < nk; d++) {
            nd = pair_vectors(&p[i], dirs[d], dof, bv, av);
            for (a = 0; a < nd; a++)
                for (b = 0; b < nd; b++) {
                    double kab = pattern_only ? 0 : kd[d] * av[a] * av[b];
                    fe_int pa, pb;
                    if (kab == 0 && !pattern_only) continue;
                    for (pa = map->ptr[dof[a]]; pa < map->ptr[dof[a] + 1]; pa++)
                        for (pb = map->ptr[dof[b]]; pb < map->ptr[dof[b] + 1]; pb++) {
                            fe_int r = map->col[pa], c = map->col[pb];
                            if (r > c) continue;
                            if (ne == cap) {
                                size_t nc = cap ? 2 * cap : 256;
                                pair_ent *t = sq_realloc(e, nc * sizeof *t);
                                if (!t) {
                                    sq_free(e);
                                    return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                                }
                                e = t;
                                cap = nc;
                            }
                            e[ne].r = r;
                            e[ne].c = c;
                            e[ne++].v = map->coef[pa] * kab * map->coef[pb]; /* 0 for a pattern */
                        }
                }
        }
    }
    *ep = e;
    *nep = ne;
    return SQ_OK;
}

/* K += each pair's stiffness (fe_contact_add_normal), or with pattern_only the entries of every
 * pair's DOF block as explicit zeros (fe_contact_add_pattern). */
static int add_pairs(fe_csc **Kp, const fe_dofmap *map, const fe_contact_pair *p, int np, int pattern_only,
                     sq_error *err)
{
    fe_csc *K = *Kp, *C = NULL;
    fe_int n = K->n, j, k, q, *cnt = NULL, nz;
    double *dense_col = NULL;
    pair_ent *e = NULL;
    size_t ne = 0;
    int rc;
    if ((rc = pair_entries(map, p, np, pattern_only, &e, &ne, err)) != SQ_OK) return rc;
    /* merge into a new CSC: column by column through a dense accumulator */
    C = sq_calloc(1, sizeof *C);
    cnt = sq_calloc((size_t)n + 1, sizeof *cnt);
    dense_col = sq_calloc((size_t)n, sizeof *dense_col);
    if (!C || !cnt || !dense_col) goto nomem;
    for (k = 0; k < (fe_int)ne; k++) cnt[e[k].c + 1]++;
    for (j = 0; j < n; j++) cnt[j + 1] += cnt[j];
    {
        fe_int *order = sq_malloc((ne ? ne : 1) * sizeof *order), *pos;
        unsigned char *mark = sq_calloc((size_t)n, 1);
        fe_int *rows = sq_malloc((size_t)n * sizeof *rows);
        if (!order || !mark || !rows) {
            sq_free(order);
            sq_free(mark);
            sq_free(rows);
            goto nomem;
        }
        pos = sq_malloc((size_t)(n + 1) * sizeof *pos);
        if (!pos) {
            sq_free(order);
            sq_free(mark);
            sq_free(rows);
            goto nomem;
        }
        memcpy(pos, cnt, (size_t)(n + 1) * sizeof *pos);
        for (k = 0; k < (fe_int)ne; k++) order[pos[e[k].c]++] = k;
        C->n = n;
        C->p = sq_calloc((size_t)n + 1, sizeof *C->p);
        C->i = sq_malloc((size_t)(K->nnz + (fe_int)ne + 1) * sizeof *C->i);
        C->x = sq_malloc((size_t)(K->nnz + (fe_int)ne + 1) * sizeof *C->x);
        if (!C->p || !C->i || !C->x) {
            sq_free(order);
            sq_free(mark);
            sq_free(rows);
            sq_free(pos);
            goto nomem;
        }
        nz = 0;
        for (j = 0; j < n; j++) {
            fe_int nr = 0;
            for (q = K->p[j]; q < K->p[j + 1]; q++) {
                fe_int r = K->i[q];
                if (!mark[r]) { mark[r] = 1; rows[nr++] = r; }
                dense_col[r] += K->x[q];
            }
            for (q = cnt[j]; q < cnt[j + 1]; q++) {
                const pair_ent *t = &e[order[q]];
                if (!mark[t->r]) { mark[t->r] = 1; rows[nr++] = t->r; }
                dense_col[t->r] += t->v;
            }
            /* sorted rows */
            {
                fe_int x, y;
                for (x = 1; x < nr; x++) {
                    fe_int v = rows[x];
                    for (y = x - 1; y >= 0 && rows[y] > v; y--) rows[y + 1] = rows[y];
                    rows[y + 1] = v;
                }
            }
            for (q = 0; q < nr; q++) {
                C->i[nz] = rows[q];
                C->x[nz++] = dense_col[rows[q]];
                dense_col[rows[q]] = 0;
                mark[rows[q]] = 0;
            }
            C->p[j + 1] = nz;
        }
        C->nnz = nz;
        sq_free(order);
        sq_free(mark);
        sq_free(rows);
        sq_free(pos);
    }
    sq_free(e);
    sq_free(cnt);
    sq_free(dense_col);
    fe_csc_free(Kp);
    *Kp = C;
    return SQ_OK;
nomem:
    sq_free(e);
    sq_free(cnt);
    sq_free(dense_col);
    fe_csc_free(&C);
    return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
}

int fe_contact_add_normal(fe_csc **Kp, const fe_dofmap *map, const fe_contact_pair *p, int np, sq_error *err)
{
    return add_pairs(Kp, map, p, np, 0, err);
}

int fe_contact_add_pattern(fe_csc **Kp, const fe_dofmap *map, const fe_contact_pair *p, int np, sq_error *err)
{
    return add_pairs(Kp, map, p, np, 1, err);
}

int fe_contact_fill(fe_csc *K, const fe_csc *P, const fe_dofmap *map, const fe_contact_pair *p, int np, sq_error *err)
{
    pair_ent *e = NULL;
    size_t ne = 0, k;
    int rc;
    if (K->n != P->n || K->nnz != P->nnz)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "contact", NULL, NULL,
                            "the matrix to fill (%lld entries) is not of the pattern's (%lld)", (long long)K->nnz,
                            (long long)P->nnz);
    if ((rc = pair_entries(map, p, np, 0, &e, &ne, err)) != SQ_OK) return rc;
    memcpy(K->x, P->x, (size_t)P->nnz * sizeof *K->x);
    for (k = 0; k < ne; k++) {
        fe_int at = fe_csc_entry(P, e[k].r, e[k].c);
        if (at < 0) {
            rc = sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "contact", NULL, NULL,
                              "a pair's entry (%lld, %lld) lies outside the pattern (fe_contact_add_pattern)",
                              (long long)e[k].r, (long long)e[k].c);
            break;
        }
        K->x[at] += e[k].v;
    }
    sq_free(e);
    return rc;
}

/* Value of mode shape i on full DOF d: phi_full = T phi (no prescribed part: shapes). */
static double shape_at(const fe_modes *md, const fe_dofmap *map, int i, fe_int d)
{
    const double *ph = md->phi + (size_t)i * (size_t)md->nfree;
    double s = 0;
    fe_int k;
    for (k = map->ptr[d]; k < map->ptr[d + 1]; k++) s += map->coef[k] * ph[map->col[k]];
    return s;
}

static int cmp_mode(const void *x, const void *y)
{
    const fe_cea_mode *a = x, *b = y;
    if (a->freq_hz != b->freq_hz) return a->freq_hz < b->freq_hz ? -1 : 1;
    return (a->real_per_s > b->real_per_s) - (a->real_per_s < b->real_per_s);
}

/* A pair's modal vectors: a_i = a_t . phi_i (the slip direction's relative motion), b_i = b . phi_i
 * (the normal gap's), over the modes of md. */
static void pair_modal(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, double *am, double *bm)
{
    fe_int dof[3 * (FE_MAX_MASTER + 1)];
    double bv[3 * (FE_MAX_MASTER + 1)], av[3 * (FE_MAX_MASTER + 1)];
    int nd = pair_vectors(p, p->t, dof, bv, av), d, i;
    for (i = 0; i < md->n; i++) {
        double sb = 0, sa = 0;
        for (d = 0; d < nd; d++) {
            double ph = shape_at(md, map, i, dof[d]);
            sb += bv[d] * ph;
            sa += av[d] * ph;
        }
        bm[i] = sb;
        am[i] = sa;
    }
}

int fe_cea_connector_damping_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, fe_int e,
                                   const double *D, double *c, sq_error *err)
{
    int n = md->n, i, j, a, b;
    double *d;
    fe_int n1, n2;
    if (e < 0 || e >= m->ne || m->etype[e] != FE_CONN3D2)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "fe_cea_connector_damping_modal: not a connector");
    n1 = m->conn[m->eptr[e]];
    n2 = m->conn[m->eptr[e] + 1];
    if (!(d = sq_malloc((size_t)(n ? n : 1) * 6 * sizeof *d))) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    for (i = 0; i < n; i++) /* each mode's relative motion across the connector */
        for (a = 0; a < 6; a++)
            d[6 * i + a] = (map->used[6 * n2 + a] ? shape_at(md, map, i, 6 * n2 + a) : 0) -
                           (map->used[6 * n1 + a] ? shape_at(md, map, i, 6 * n1 + a) : 0);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double v = 0;
            for (a = 0; a < 6; a++)
                for (b = 0; b < 6; b++) v += d[6 * i + a] * D[6 * a + b] * d[6 * j + b];
            c[(size_t)i * n + j] += v;
        }
    sq_free(d);
    return SQ_OK;
}

/* Structural damping on the modal basis: a part with loss factor eta has the complex stiffness
 * K_e (1 + i eta) (the hysteretic model; Abaqus's *DAMPING, STRUCTURAL), so the reduced problem
 * takes H = Phi^T K_eta Phi, K_eta = sum eta_e K_e, beside W^2: a lone mode has
 * lambda = i w sqrt(1 + i eta_i), Re = -eta_i w / 2 to first order, with eta_i = h_ii / w_i^2 its
 * modal strain energy's loss factor. The parts' different loss factors make H non-proportional:
 * its off-diagonal terms couple the modes. H is a congruence of K_eta, so the complex eigenvalues
 * do not depend on the basis chosen within its span. */
int fe_cea_structural_modal(const fe_mesh *m, const fe_dofmap *map, const fe_modes *md, double **h, fe_csc **keta,
                            sq_error *err)
{
    fe_csc *Keta = NULL;
    double *Y = NULL, *H = NULL;
    int n = md->n, i, j, rc;
    *h = NULL;
    if (keta) *keta = NULL;
    if (n < 1) return SQ_OK;
    if ((rc = fe_assemble_loss(m, map, &Keta, err)) != SQ_OK || !Keta) return rc;
    Y = sq_malloc((size_t)n * (size_t)map->nfree * sizeof *Y);
    H = sq_malloc((size_t)n * (size_t)n * sizeof *H);
    if (!Y || !H) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    if ((rc = fe_csc_symm(Keta, n, md->phi, Y, err)) != SQ_OK) goto done; /* every mode in one pass per panel */
    /* H = Phi^T Y, column-major n x n; symmetrised (round-off) */
    sq_gemm(1, n, n, (int)map->nfree, 1.0, md->phi, (int)map->nfree, Y, (int)map->nfree, 0.0, H, n);
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) H[(size_t)j * n + i] = H[(size_t)i * n + j] = 0.5 * (H[(size_t)j * n + i] + H[(size_t)i * n + j]);
    *h = H; /* symmetric: row-major and column-major alike */
    H = NULL;
    if (keta) {
        *keta = Keta;
        Keta = NULL;
    }
done:
    fe_csc_free(&Keta);
    sq_free(Y);
    sq_free(H);
    return rc;
}

int fe_cea_friction_modal(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu,
                          double *kf, sq_error *err)
{
    int m = md->n, i, j, q;
    double *am = sq_malloc(2 * (size_t)(m ? m : 1) * sizeof *am), *bm;
    if (!am) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    bm = am + m;
    memset(kf, 0, (size_t)m * (size_t)m * sizeof *kf);
    for (q = 0; q < np; q++) {
        pair_modal(md, map, &p[q], am, bm);
        for (i = 0; i < m; i++)
            for (j = 0; j < m; j++) kf[i * m + j] += mu * p[q].kn * am[i] * bm[j];
    }
    sq_free(am);
    return SQ_OK;
}

int fe_cea_friction_forms(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu, int nx,
                          const double complex *x, double complex *xkx, double *xsx, sq_error *err)
{
    int m = md->n, q, v, i;
    double *am = sq_malloc(2 * (size_t)(m ? m : 1) * sizeof *am), *bm;
    if (!am) return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    bm = am + m;
    for (v = 0; v < nx; v++) xkx[v] = xsx[v] = 0;
    for (q = 0; q < np; q++) {
        pair_modal(md, map, &p[q], am, bm);
        for (v = 0; v < nx; v++) { /* x^H a (b^T x), and the symmetric part's real (x^H a)(b^T x) */
            const double complex *xv = x + (size_t)v * m;
            double complex ha = 0, hb = 0, ta = 0, tb = 0;
            for (i = 0; i < m; i++) {
                ha += conj(xv[i]) * am[i];
                hb += conj(xv[i]) * bm[i];
                ta += am[i] * xv[i];
                tb += bm[i] * xv[i];
            }
            xkx[v] += mu * p[q].kn * ha * tb;
            xsx[v] += 0.5 * mu * p[q].kn * creal(ha * tb + hb * ta);
        }
    }
    sq_free(am);
    return SQ_OK;
}

int fe_cea_solve(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np,
                 double mu, const fe_cea_opts *o, fe_cea_mode *out, int *nout, sq_error *err)
{
    return fe_cea_solve_vectors(md, map, p, np, mu, o, out, nout, NULL, err);
}

int fe_cea_solve_vectors(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p,
                         int np, double mu, const fe_cea_opts *o, fe_cea_mode *out, int *nout,
                         double complex *qv, sq_error *err)
{
    return fe_cea_solve_lr(md, map, p, np, mu, o, out, nout, qv, NULL, NULL, err);
}

int fe_cea_solve_lr(const fe_modes *md, const fe_dofmap *map, const fe_contact_pair *p, int np, double mu,
                    const fe_cea_opts *o, fe_cea_mode *out, int *nout, double complex *qv, double complex *ql,
                    double complex *den, sq_error *err)
{
    int m = md->n, i, j, q, rc, cnt = 0;
    size_t N = 2 * (size_t)m;
    double *kf = NULL, *A = NULL, *bm = NULL, *am = NULL, *cf = NULL, *Cr = NULL;
    double complex *lam = NULL, *Z = NULL;
    size_t c;
    *nout = 0;
    if (m < 1) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "no real modes");
    if (!(mu >= 0 && mu <= 2))
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "mu", NULL, "in [0, 2]", "friction coefficient %g", mu);
    if (ql && (!qv || !den)) return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, NULL, NULL, NULL, "fe_cea_solve_lr: left vectors need the right ones");
    kf = sq_calloc((size_t)m * m, sizeof *kf);
    cf = sq_calloc((size_t)m * m, sizeof *cf);
    A = sq_calloc(N * N, sizeof *A);
    bm = sq_malloc((size_t)m * sizeof *bm);
    am = sq_malloc((size_t)m * sizeof *am);
    lam = sq_malloc(N * sizeof *lam);
    if (ql) Cr = sq_malloc((size_t)m * m * sizeof *Cr);
    if (!kf || !cf || !A || !bm || !am || !lam || (ql && !Cr)) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    /* k_f = Phi^T K_f Phi = mu sum_pairs kn (a_t . phi_i)(b . phi_j) */
    for (q = 0; q < np; q++) {
        pair_modal(md, map, &p[q], am, bm);
        for (i = 0; i < m; i++)
            for (j = 0; j < m; j++) {
                kf[i * m + j] += mu * p[q].kn * am[i] * bm[j];
                /* friction damping: dF_t = -dmu/dv N0 (t . du_rel/dt) -> c_f = dmu/dv N0 a_t a_t^T */
                cf[i * m + j] += p[q].dmu_dv * p[q].N0 * am[i] * am[j];
            }
    }
    /* A = [[0, I], [-(W^2 + k_f), -c]],  c = alpha + beta w^2 + 2 zeta w on the diagonal */
    for (i = 0; i < m; i++) {
        double w2 = md->omega2[i] > 0 ? md->omega2[i] : 0;
        A[(size_t)i * N + (size_t)(m + i)] = 1.0;
        for (j = 0; j < m; j++) {
            A[(size_t)(m + i) * N + (size_t)j] = -kf[i * m + j] - (i == j ? w2 : 0);
            A[(size_t)(m + i) * N + (size_t)(m + j)] =
                -cf[i * m + j] - (o && o->gyro ? o->omega * o->gyro[(size_t)i * m + j] : 0) -
                (o && o->cvisc ? o->cvisc[(size_t)i * m + j] : 0);
        }
        A[(size_t)(m + i) * N + (size_t)(m + i)] -=
            o ? o->rayleigh_alpha + o->rayleigh_beta * w2 + 2 * o->modal_zeta * sqrt(w2) : 0;
        if (Cr)
            for (j = 0; j < m; j++) Cr[i * m + j] = -A[(size_t)(m + i) * N + (size_t)(m + j)];
    }
    if (o && o->cstruct) { /* structural damping: K + i H, a complex matrix */
        Z = sq_malloc(N * N * sizeof *Z);
        if (!Z) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        for (c = 0; c < N * N; c++) Z[c] = A[c];
        for (i = 0; i < m; i++)
            for (j = 0; j < m; j++) Z[(size_t)(m + i) * N + (size_t)j] -= I * o->cstruct[(size_t)i * m + j];
    }
    if (qv) {
        double complex *V = sq_malloc(N * N * sizeof *V), *U = ql ? sq_malloc(N * N * sizeof *U) : NULL;
        size_t r2;
        if (!V || (ql && !U)) {
            sq_free(V);
            sq_free(U);
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            goto done;
        }
        rc = Z ? sq_zdense_eig((int)N, Z, lam, U, V, err) : sq_dense_eigvecs_lr((int)N, A, lam, U, V, err);
        for (c = 0; rc == SQ_OK && c < N; c++) {
            for (r2 = 0; r2 < (size_t)m; r2++) qv[c * (size_t)m + r2] = V[r2 * N + c];
            if (ql) { /* u^H A = lambda u^H gives u2^H (lambda^2 + lambda C + K) = 0: y = conj(u2) */
                double complex d = 0;
                for (r2 = 0; r2 < (size_t)m; r2++) ql[c * (size_t)m + r2] = conj(U[((size_t)m + r2) * N + c]);
                for (r2 = 0; r2 < (size_t)m; r2++) { /* y^T (2 lambda I + C) q */
                    double complex cq = 2 * lam[c] * V[r2 * N + c];
                    size_t c2;
                    for (c2 = 0; c2 < (size_t)m; c2++) cq += Cr[r2 * (size_t)m + c2] * V[c2 * N + c];
                    d += ql[c * (size_t)m + r2] * cq;
                }
                den[c] = d;
            }
        }
        sq_free(V);
        sq_free(U);
        if (rc != SQ_OK) goto done;
    } else if ((rc = Z ? sq_zdense_eig((int)N, Z, lam, NULL, NULL, err) : sq_dense_eigvals((int)N, A, lam, err)) != SQ_OK) {
        goto done;
    }
    for (i = 0; i < (int)N; i++) {
        double re = creal(lam[i]), im = cimag(lam[i]), mag = cabs(lam[i]);
        if (im < 0) continue; /* the conjugates; with a complex stiffness the mirror roots, growing
                               * at +eta w / 2: the hysteretic model holds for w > 0 only */
        out[cnt].freq_hz = im / (2 * SQ_PI);
        out[cnt].real_per_s = re;
        out[cnt].damping_ratio = mag > 0 ? -re / mag : 0;
        out[cnt].unstable = re > 1e-9 * mag;
        out[cnt].index = i;
        cnt++;
    }
    qsort(out, (size_t)cnt, sizeof *out, cmp_mode);
    for (i = 1; i < cnt; i++) { /* a coupled pair (one frequency, +-Re) in the order of Re, whatever
                                 * the round-off in their frequencies */
        if (out[i].freq_hz - out[i - 1].freq_hz <= 1e-8 * out[i].freq_hz && out[i].real_per_s < out[i - 1].real_per_s) {
            fe_cea_mode t = out[i];
            out[i] = out[i - 1];
            out[i - 1] = t;
        }
    }
    *nout = cnt;
    rc = SQ_OK;
done:
    sq_free(kf);
    sq_free(cf);
    sq_free(A);
    sq_free(bm);
    sq_free(am);
    sq_free(lam);
    sq_free(Cr);
    sq_free(Z);
    return rc;
}
