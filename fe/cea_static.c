/* cea_static.c: the corner study's static step -- the loads (brake pressure, the wheel load on
 * the hub, the linearised bearing's own load), the pads' and joints' contact solved together, the
 * hub unit's Newton at its operating load, each joint's state, the pad statistics, the backplates'
 * tilt against the friction ring, and the pad's plane and patches for the maps. */
#include "fe.h"
#include "fe_study.h"
#include "fe_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Small rigid rotation of the nodes nodes[0..n-1] (internal; mark[] 1 where taken) under u:
 * least squares u_i = t + theta x r_i (r_i from their centroid), J theta = sum r_i x (u_i - u_mean)
 * with J = sum (|r|^2 I - r r^T). Returns SQ_ERR_NUMERIC when the points are collinear. */
static int rigid_rotation(const fe_mesh *m, const double *u, const fe_int *nodes, fe_int n, double *theta)
{
    double c[3] = {0, 0, 0}, um[3] = {0, 0, 0}, J[9] = {0}, b[3] = {0, 0, 0};
    fe_int i;
    int a, d;
    if (n < 3) return SQ_ERR_NUMERIC;
    for (i = 0; i < n; i++)
        for (d = 0; d < 3; d++) {
            c[d] += m->x[3 * nodes[i] + d] / n;
            um[d] += u[6 * nodes[i] + d] / n;
        }
    for (i = 0; i < n; i++) {
        double r[3], du[3], rxu[3], r2;
        for (d = 0; d < 3; d++) {
            r[d] = m->x[3 * nodes[i] + d] - c[d];
            du[d] = u[6 * nodes[i] + d] - um[d];
        }
        r2 = sq_v3_dot(r, r);
        sq_v3_cross(r, du, rxu);
        for (a = 0; a < 3; a++) {
            b[a] += rxu[a];
            for (d = 0; d < 3; d++) J[3 * a + d] += (a == d ? r2 : 0) - r[a] * r[d];
        }
    }
    if (sq_dense_solve(3, 1, J, b, NULL) != SQ_OK) return SQ_ERR_NUMERIC;
    memcpy(theta, b, 3 * sizeof *theta);
    return SQ_OK;
}

/* The backplate's tilt against the friction ring under pad p (see fe_cea_run.pad_tilt). */
static int pad_tilt(const fe_cea_study *s, fe_cea_run *r, int p, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_set *es = fe_mesh_elset(m, s->pads[p].backplate);
    unsigned char *mark = sq_calloc((size_t)m->nn, 1);
    fe_int *nodes = sq_malloc((size_t)m->nn * sizeof *nodes), n = 0, e, k;
    double tb[3], tr[3], c[3] = {0, 0, 0}, A = 0, rh[3], th[3], a;
    int i, d, rc = SQ_OK;
    if (!mark || !nodes) {
        rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
        goto done;
    }
    for (e = 0; e < es->n; e++)
        for (k = m->eptr[es->items[e]]; k < m->eptr[es->items[e] + 1]; k++)
            if (!mark[m->conn[k]]) {
                mark[m->conn[k]] = 1;
                nodes[n++] = m->conn[k];
            }
    if (rigid_rotation(m, r->contact.u, nodes, n, tb) != SQ_OK) goto degenerate;
    memset(mark, 0, (size_t)m->nn);
    n = 0;
    for (i = r->pad_first[p]; i < r->pad_first[p] + r->pad_np[p]; i++) { /* the ring's face under the pad */
        const fe_contact_pair *pr = &r->cs.pairs[i];
        int j;
        for (j = 0; j < pr->nm; j++)
            if (!mark[pr->master[j]]) {
                mark[pr->master[j]] = 1;
                nodes[n++] = pr->master[j];
            }
        for (d = 0; d < 3; d++) c[d] += r->cs.area[i] * m->x[3 * pr->slave + d];
        A += r->cs.area[i];
    }
    if (rigid_rotation(m, r->contact.u, nodes, n, tr) != SQ_OK) goto degenerate;
    for (d = 0; d < 3; d++) c[d] = c[d] / A - s->axis_point[d]; /* the pad's radial and tangential axes */
    a = sq_v3_dot(c, s->axis_dir);
    for (d = 0; d < 3; d++) rh[d] = c[d] - a * s->axis_dir[d];
    a = sq_v3_norm(rh);
    if (!(a > 0)) goto degenerate;
    for (d = 0; d < 3; d++) rh[d] /= a;
    sq_v3_cross(s->axis_dir, rh, th);
    for (d = 0; d < 3; d++) tb[d] -= tr[d];
    r->pad_tilt[p][0] = sq_v3_dot(tb, rh);
    r->pad_tilt[p][1] = sq_v3_dot(tb, th);
    r->pad_has_tilt[p] = 1;
    goto done;
degenerate:
    rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, s->pads[p].backplate, NULL, NULL,
                      "pad %s: the backplate or the ring face under it is too small for a rigid fit (collinear "
                      "nodes, or a pad on the axis)", s->pads[p].name);
done:
    sq_free(mark);
    sq_free(nodes);
    return rc;
}

/* In-plane coordinates of pad p for its pressure map and centre of pressure: tangential
 * (sliding) and radial about the disc axis, in the frame through the pad face's area centroid
 * (so the centre of pressure moves in it), mm. */
void fe_cea_pad_plane(const fe_cea_study *s, const fe_cea_run *r, int p, const double *x, double *t, double *rad)
{
    double c[3] = {0, 0, 0}, rh[3], th[3], d[3], a, A = 0;
    int k, i;
    for (i = r->pad_first[p]; i < r->pad_first[p] + r->pad_np[p]; i++) {
        const double *xs = s->base.mesh->x + 3 * r->cs.pairs[i].slave;
        for (k = 0; k < 3; k++) c[k] += r->cs.area[i] * xs[k];
        A += r->cs.area[i];
    }
    for (k = 0; k < 3; k++) c[k] = A > 0 ? c[k] / A - s->axis_point[k] : 0;
    a = sq_v3_dot(c, s->axis_dir);
    for (k = 0; k < 3; k++) rh[k] = c[k] - a * s->axis_dir[k];
    a = sq_v3_norm(rh);
    if (!(a > 0)) { /* a pad on the axis: any normal */
        double e[3] = {1, 0, 0};
        if (fabs(s->axis_dir[0]) > 0.9) e[0] = 0, e[1] = 1;
        sq_v3_cross(s->axis_dir, e, rh);
        a = sq_v3_norm(rh);
    }
    for (k = 0; k < 3; k++) rh[k] /= a;
    sq_v3_cross(s->axis_dir, rh, th);
    sq_v3_sub(x, s->axis_point, d);
    *t = 1e3 * sq_v3_dot(d, th);
    *rad = 1e3 * sq_v3_dot(d, rh);
}

int fe_cea_pad_patches(const fe_cea_study *s, const fe_cea_run *r, int p, int (**quads)[4])
{
    const fe_mesh *m = s->base.mesh;
    const fe_surface *sf = &m->surf[fe_mesh_surface(m, s->pads[p].pad_surface)];
    int *pair = sq_malloc((size_t)(m->nn ? m->nn : 1) * sizeof *pair), (*q)[4] = NULL, n = 0;
    fe_int k, f;
    *quads = NULL;
    if (!pair) return -1;
    for (k = 0; k < m->nn; k++) pair[k] = -1;
    for (k = r->pad_first[p]; k < r->pad_first[p] + r->pad_np[p]; k++) pair[r->cs.pairs[k].slave] = (int)k;
    q = sq_malloc((size_t)(5 * sf->n + 1) * sizeof *q);
    if (!q) {
        sq_free(pair);
        return -1;
    }
    for (f = 0; f < sf->n; f++) {
        fe_int fn[8];
        int nn = fe_face_nodes(m, sf->faces[f].elem, sf->faces[f].face, fn), c, j, ok = 1, id[8];
        if (nn <= 0) continue;
        for (j = 0; j < nn; j++) ok &= (id[j] = pair[fn[j]]) >= 0;
        if (!ok) continue; /* a face node with no pair (off the disc face): not drawn */
        c = nn == 4 || nn == 8 ? 4 : 3;
        if (nn == c) { /* linear face: one patch */
            for (j = 0; j < 4; j++) q[n][j] = id[j < c ? j : c - 1];
            n++;
            continue;
        }
        for (j = 0; j < c; j++) { /* corner triangles: corner j, the mids beside it */
            q[n][0] = id[j];
            q[n][1] = id[c + j];
            q[n][2] = q[n][3] = id[c + (j + c - 1) % c];
            n++;
        }
        for (j = 0; j < 4; j++) q[n][j] = id[c + (j < c ? j : c - 1)]; /* the mids' middle patch */
        n++;
    }
    sq_free(pair);
    *quads = q;
    return n;
}

/* FNV-1a over n bytes, from h. */
static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t k;
    for (k = 0; k < n; k++) h = (h ^ b[k]) * 1099511628211ull;
    return h;
}

/* What the assembled matrices depend on: the mesh's geometry, elements and properties (the hub
 * unit's connector but its stiffness, which is updated in place). */
static unsigned long long mesh_fingerprint(const fe_cea_study *s)
{
    const fe_mesh *m = s->base.mesh;
    unsigned long long h = 1469598103934665603ull;
    int k, bp = s->bearing_model && s->bearing_at_load ? m->esec[s->bearing_elem] : -1;
    h = fnv(h, m->x, 3 * (size_t)m->nn * sizeof *m->x);
    h = fnv(h, m->etype, (size_t)m->ne);
    h = fnv(h, m->eptr, ((size_t)m->ne + 1) * sizeof *m->eptr);
    h = fnv(h, m->conn, (size_t)m->eptr[m->ne] * sizeof *m->conn);
    h = fnv(h, m->esec, (size_t)m->ne * sizeof *m->esec);
    h = fnv(h, m->mat, (size_t)m->nmat * sizeof *m->mat);
    h = fnv(h, m->sec, (size_t)m->nsec * sizeof *m->sec);
    h = fnv(h, m->ori, (size_t)m->nori * sizeof *m->ori);
    for (k = 0; k < m->nprop; k++) {
        fe_elprop p;
        memcpy(&p, &m->prop[k], sizeof p); /* its padding too: the bytes hashed */
        if (k == bp) memset(p.K6, 0, sizeof p.K6);
        h = fnv(h, &p, sizeof p);
    }
    return h;
}

static unsigned long long map_fingerprint(const fe_dofmap *map)
{
    unsigned long long h = 1469598103934665603ull;
    h = fnv(h, &map->nfree, sizeof map->nfree);
    h = fnv(h, map->ptr, ((size_t)map->nfull + 1) * sizeof *map->ptr);
    h = fnv(h, map->col, (size_t)map->ptr[map->nfull] * sizeof *map->col);
    h = fnv(h, map->coef, (size_t)map->ptr[map->nfull] * sizeof *map->coef);
    return fnv(h, map->kind, (size_t)map->nfull);
}

/* The stiffness (and with_mass the mass) on map: the study's assembly without the hub unit's
 * connector (its stiffness zero, its entries kept) when it fits, plus the connector as it is now,
 * else a new one. Always rest + connector, whatever came before: a case's numbers do not depend on
 * which cases its process ran first (MPI ranks against a serial run, to 1e-9). A static step of a
 * case (bearing passes, the attribution's reference) assembles once: 14 s of a 40 s pass on the
 * medium corner. */
static int assembled(fe_cea_study *s, const fe_dofmap *map, int with_mass, const fe_system **sys,
                     const sq_progress *prog, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    unsigned long long hm = mesh_fingerprint(s), hp = map_fingerprint(map);
    int bp = s->bearing_model && s->bearing_at_load ? m->esec[s->bearing_elem] : -1, rc, i;
    *sys = NULL;
    if (!(s->asm_rest.K && s->asm_mesh == hm && s->asm_map == hp && (s->asm_rest.M || !with_mass))) {
        double now[36];
        fe_system_free(&s->asm_rest);
        fe_csc_free(&s->asm_sys.K);
        fe_csc_free(&s->asm_Mlinks);
        if (bp >= 0) { /* the rest: the connector's stiffness zero while assembling */
            memcpy(now, m->prop[bp].K6, sizeof now);
            memset(m->prop[bp].K6, 0, sizeof now);
        }
        rc = fe_assemble(m, map, with_mass, NULL, &s->asm_rest, prog, err);
        if (bp >= 0) memcpy(m->prop[bp].K6, now, sizeof now);
        if (rc != SQ_OK) return rc;
        s->asm_mesh = hm;
        s->asm_map = hp;
    }
    if (!s->asm_sys.K && !(s->asm_sys.K = fe_csc_copy(s->asm_rest.K)))
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    memcpy(s->asm_sys.K->x, s->asm_rest.K->x, (size_t)s->asm_rest.K->nnz * sizeof *s->asm_sys.K->x);
    if (bp >= 0 && (rc = fe_assemble_element_add(s->asm_sys.K, m, map, s->bearing_elem, 1, err)) != SQ_OK) return rc;
    s->asm_sys.ngrounded = 0;
    for (i = 0; i < s->nconn; i++) /* the suspension's links on the coupled connections */
        if (s->conn[i].coupled) {
            int first = (int)s->conn[i].dofs[0] - 1, n = (int)s->conn[i].dofs[1] - first;
            if (s->asm_sys.ngrounded == FE_MAX_GROUNDED)
                return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, "connections", NULL, NULL,
                                    "more than %d coupled connections", FE_MAX_GROUNDED);
            s->asm_sys.grounded[s->asm_sys.ngrounded++] = s->conn_node[i];
            if ((rc = fe_assemble_node_block_add(s->asm_sys.K, m, map, s->conn_node[i], first, n, s->conn[i].K,
                                                 s->conn[i].coupling, err)) != SQ_OK)
                return rc;
        }
    s->asm_sys.M = s->asm_rest.M; /* borrowed: the rest's, or with the links' masses its copy */
    s->asm_sys.mass_total = s->asm_rest.mass_total;
    if (s->asm_rest.M) {
        int any = 0;
        for (i = 0; i < s->nconn; i++)
            if (s->conn[i].coupled) any |= s->conn[i].M[0] != 0 || s->conn[i].M[4] != 0 || s->conn[i].M[8] != 0;
        if (any) {
            fe_int nodes[FE_MAX_CONN];
            int nn = 0;
            for (i = 0; i < s->nconn; i++)
                if (s->conn[i].coupled) nodes[nn++] = s->conn_node[i];
            fe_csc_free(&s->asm_Mlinks); /* the rest's mass with room for the links' blocks */
            if (!(s->asm_Mlinks = fe_csc_with_node_blocks(s->asm_rest.M, map, nodes, nn)))
                return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            for (i = 0; i < s->nconn; i++)
                if (s->conn[i].coupled) {
                    if ((rc = fe_assemble_node_block_add(s->asm_Mlinks, m, map, s->conn_node[i], 0, 3, s->conn[i].M,
                                                         s->conn[i].coupling, err)) != SQ_OK)
                        return rc;
                    s->asm_sys.mass_total += s->conn[i].M[0];
                }
            s->asm_sys.M = s->asm_Mlinks;
        }
    }
    *sys = &s->asm_sys;
    return SQ_OK;
}

static int static_once(fe_cea_study *s, fe_cea_run *out, const fe_contact_result *start, int with_mass,
                       fe_contact_reuse *reuse, const sq_progress *prog, sq_error *err)
{
    fe_mesh *m = s->base.mesh;
    fe_dofmap *map = NULL;
    double *f = NULL, *g = NULL;
    int rc, i;
    memset(out, 0, sizeof *out);
    if ((rc = fe_dofmap_build(m, s->base.extra, s->nextra, &map, err)) != SQ_OK) return rc;
    out->dofs = map;
    f = sq_calloc((size_t)map->nfull, sizeof *f);
    g = sq_calloc((size_t)map->nfull, sizeof *g);
    if (!f || !g) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (i = 0; i < s->npress; i++) { /* the clamp force: the mean resultant of the surfaces */
        double F[3] = {0, 0, 0};
        fe_int k;
        int d;
        for (k = 0; k < map->nfull; k++) g[k] = 0;
        if ((rc = fe_surface_pressure(m, s->press_surf[i], s->pressure_MPa * 1e6, g, err)) != SQ_OK) goto done;
        for (k = 0; k < m->nn; k++)
            for (d = 0; d < 3; d++) F[d] += g[6 * k + d];
        for (k = 0; k < map->nfull; k++) f[k] += g[k];
        out->applied_force += sq_v3_norm(F) / s->npress;
    }
    if (s->wheel_ref >= 0) { /* the wheel-centre load, moved to the hub's reference node */
        double r[3], rf[3];
        int d;
        sq_v3_sub(s->wheel_point, m->x + 3 * s->wheel_ref, r);
        sq_v3_cross(r, s->wheel_F, rf);
        for (d = 0; d < 3; d++) {
            f[6 * s->wheel_ref + d] += s->wheel_F[d];
            f[6 * s->wheel_ref + 3 + d] += s->wheel_M[d] + rf[d];
        }
    }
    for (i = 0; i < s->nconn; i++) /* the links' wrench on a coupled connection */
        if (s->conn[i].coupled) {
            int d, first = (int)s->conn[i].dofs[0] - 1;
            for (d = first; d < (int)s->conn[i].dofs[1]; d++) f[6 * s->conn_node[i] + d] += s->conn[i].f[d - first];
        }
    if (s->bearing_model && s->bearing_at_load) { /* the linearised bearing's own load */
        int d;
        for (d = 0; d < 6; d++) {
            f[6 * s->bearing_node[1] + d] += s->bearing_p[d];
            f[6 * s->bearing_node[0] + d] -= s->bearing_p[d];
        }
    }
    for (i = 0; i < s->npads; i++) {
        fe_contact_set one;
        const fe_cea_pad *pd = &s->pads[i];
        int k;
        if ((rc = fe_contact_build(m, fe_mesh_surface(m, pd->pad_surface), fe_mesh_surface(m, pd->disc_surface), s->penalty,
                                   s->search, s->axis_point, s->axis_dir, &one, err)) != SQ_OK) goto done;
        {
            double paired = 0;
            for (k = 0; k < one.np; k++) {
                one.pairs[k].kt = s->tpenalty * one.area[k];
                paired += one.area[k];
            }
            /* a pad face that does not all pair with the disc has a smaller nominal area: its
             * unpaired part carries nothing and the pressure statistics change (issue 17: 1e-5 m
             * paired 1.5e-3 of the pad's 4.0e-3 m^2 and tripled Sq, without a word) */
            if (paired < FE_PAD_PAIRED_MIN * one.area_surface)
                sq_warn(&out->warn, SQ_WARN_CHECK, pd->name,
                        "only %.1f %% of the pad face %s (%.4g of %.4g m^2) lies within contact.search_m = %g m of "
                        "the disc face %s: the rest carries no pressure and Sq is of the paired part (raise "
                        "contact.search_m above the pad's largest gap to the disc)",
                        100 * paired / one.area_surface, pd->pad_surface, paired, one.area_surface, s->search,
                        pd->disc_surface);
        }
        out->pad_first[i] = out->cs.np;
        out->pad_np[i] = one.np;
        rc = fe_contact_append(&out->cs, &one, err);
        fe_contact_set_free(&one);
        if (rc != SQ_OK) goto done;
    }
    out->npads = s->npads;
    out->cs.mu = s->static_mu;
    if (s->law_curve) out->cs.law = &s->law;
    for (i = 0; i < s->njoints; i++) { /* the contact joints */
        const fe_cea_joint *jt = &s->joints[i];
        fe_contact_set *j;
        if (!jt->model) continue;
        j = &out->jcs[out->njcs];
        if (i >= 2) { /* the ears, the pins: point contacts of the reference nodes */
            const fe_cea_points *J = i == 2 ? &s->ears : &s->pins;
            int q;
            memset(j, 0, sizeof *j);
            j->pairs = sq_calloc((size_t)J->n, sizeof *j->pairs);
            j->g0 = sq_calloc((size_t)J->n, sizeof *j->g0);
            j->area = sq_calloc((size_t)J->n, sizeof *j->area);
            if (!j->pairs || !j->g0 || !j->area) {
                fe_contact_set_free(j);
                rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
                goto done;
            }
            j->np = J->n;
            for (q = 0; q < J->n; q++) {
                fe_contact_pair *pp = &j->pairs[q];
                pp->slave = J->ear[q];
                pp->nm = 1;
                pp->master[0] = J->abut[q];
                pp->w[0] = 1;
                memcpy(pp->n, J->normal[q], sizeof pp->n);
                pp->kn = J->kn[q];
                j->g0[q] = J->clearance;
                j->area[q] = 1; /* kstick below is per pair, N/m */
            }
            j->joint = 1;
            j->joint_mu = J->mu;
            j->kstick = J->stick_ratio * J->kn[0];
            out->jcs_joint[out->njcs++] = i;
            continue;
        }
        if ((rc = fe_contact_build(m, jt->slave, jt->master, jt->penalty, s->search, NULL, NULL, j, err)) != SQ_OK)
            goto done;
        j->joint = 1;
        j->joint_mu = jt->mu;
        j->kstick = jt->stick_ratio * jt->penalty;
        out->jcs_joint[out->njcs++] = i;
    }
    sq_progress_report(prog, "contact", 0.0);
    {
        fe_contact_set sets[1 + FE_MAX_JOINTS];
        const fe_system *given = NULL;
        int first = out->cs.np;
        sets[0] = out->cs;
        for (i = 0; i < out->njcs; i++) sets[1 + i] = out->jcs[i];
        if (!(reuse && reuse->K0) && (rc = assembled(s, map, with_mass, &given, prog, err)) != SQ_OK) goto done;
        if ((rc = fe_contact_solve_planned(m, map, sets, 1 + out->njcs, f, with_mass, start, reuse, &s->contact_plan,
                                           given, &out->contact, prog, err)) != SQ_OK)
            goto done;
        for (i = 0; i < out->njcs; i++) { /* each joint's state */
            const fe_contact_set *j = &out->jcs[i];
            fe_joint_stats *js = &out->joint_stats[i];
            double A = 0, Ac = 0, As = 0;
            int k, d;
            memset(js, 0, sizeof *js);
            for (k = 0; k < j->np; k++) {
                int gi = first + k;
                const double *x = m->x + 3 * j->pairs[k].slave;
                A += j->area[k];
                if (!out->contact.active[gi]) continue;
                Ac += j->area[k];
                if (out->contact.stick[gi]) As += j->area[k];
                js->normal_force += out->contact.force[gi];
                for (d = 0; d < 3; d++) {
                    js->traction[d] += out->contact.traction[gi][d];
                    js->centre[d] += out->contact.force[gi] * x[d];
                }
            }
            for (d = 0; d < 3; d++) {
                js->centre[d] = js->normal_force > 0 ? js->centre[d] / js->normal_force : 0;
                /* the solver settles the contact forces to 1e-12 of their sum (the pads' and all
                 * joints'): a resultant below 1e-8 of the joint's normal force (a free piston's net
                 * drag, 6e-6 N of 2437 N measured with the ears in contact) is its round-off */
                if (fabs(js->traction[d]) < 1e-8 * js->normal_force) js->traction[d] = 0;
            }
            js->contact_ratio = A > 0 ? Ac / A : 0;
            js->stick_ratio = Ac > 0 ? As / Ac : 0;
            first += j->np;
        }
    }
    for (i = 0; i < s->npads; i++) {
        fe_contact_stats_range(m, &out->cs, &out->contact, out->pad_first[i], out->pad_np[i], &out->pad_stats[i]);
        if (out->pad_stats[i].contact_ratio <= 0) {
            rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, s->pads[i].pad_surface, NULL, NULL,
                              "pad %s never closes on %s (the other pads carry the %.4g N clamp force)",
                              s->pads[i].name, s->pads[i].disc_surface, out->applied_force);
            goto done;
        }
    }
    fe_contact_stats(m, &out->cs, &out->contact, &out->stats);
    for (i = 0; i < s->npads; i++)
        if (s->pads[i].backplate && (rc = pad_tilt(s, out, i, err)) != SQ_OK) goto done;
    out->dof = map->nfree;
    rc = SQ_OK;
done:
    sq_free(f);
    sq_free(g);
    if (rc != SQ_OK) fe_cea_run_free(out);
    return rc;
}

int fe_cea_study_static_as_is(fe_cea_study *s, fe_cea_run *out, const fe_contact_result *start, int with_mass,
                              fe_contact_reuse *reuse, const sq_progress *prog, sq_error *err)
{
    int rc = static_once(s, out, start, with_mass, reuse, prog, err);
    if (rc == SQ_OK && s->bearing_model && s->bearing_at_load) {
        out->bearing_passes = s->bearing_passes;
        memcpy(out->bearing_load, s->bearing_load, sizeof out->bearing_load);
        out->bearing_state = s->bearing_state;
    }
    return rc;
}

/* The static step; with bearing.at_operating_load, Newton on the hub unit: each solve has the
 * connector linearised at the last solve's hub motion (fe_cea_bearing_linearise; the first time
 * about the balls' equilibrium with the load the linear connector carried), until a solve moves
 * the motion by less than 1e-2 of itself (Newton: the error is then about 0.4 times its square,
 * measured 1e-5 on the corner, where the second solve moves it by 5e-3; 8 solves at most),
 * always from the preload (so a result does not depend on the step before). A call on a reference's stiffness (reuse
 * already made) keeps the reference's linearisation. */
int fe_cea_study_static(fe_cea_study *s, fe_cea_run *out, const fe_contact_result *start, int with_mass,
                        fe_contact_reuse *reuse, const sq_progress *prog, sq_error *err)
{
    int rc, pass;
    s->bearing_passes = 1;
    if (!(s->bearing_model && s->bearing_at_load) || (reuse && reuse->K0))
        return static_once(s, out, start, with_mass, reuse, prog, err);
    fe_cea_bearing_reset(s);
    if ((rc = static_once(s, out, start, with_mass, reuse, prog, err)) != SQ_OK) return rc;
    for (pass = 2;; pass++) {
        fe_cea_run prev;
        double moved;
        if ((rc = fe_cea_bearing_linearise(s, out->contact.u, pass == 2, 1e-2, &moved, err)) != SQ_OK) {
            fe_cea_run_free(out);
            return rc;
        }
        if (moved <= 1e-2) break;
        if (pass > 8) {
            fe_cea_run_free(out);
            return sq_error_set(err, SQ_ERR_NUMERIC, s->base.mesh->path, 0, 0, s->bearing_elset, NULL, NULL,
                                "the hub unit's load did not settle in 8 static solves (bearing.at_operating_load; "
                                "its motion still moved by %.3g of itself)", moved);
        }
        prev = *out;
        if (reuse) fe_contact_reuse_free(reuse); /* made again on the new stiffness */
        rc = static_once(s, out, &prev.contact, with_mass, reuse, prog, err);
        fe_cea_run_free(&prev);
        if (rc != SQ_OK) return rc;
        s->bearing_passes = pass;
    }
    out->bearing_passes = s->bearing_passes;
    memcpy(out->bearing_load, s->bearing_load, sizeof out->bearing_load);
    out->bearing_state = s->bearing_state;
    return SQ_OK;
}
