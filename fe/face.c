/* face.c: shape functions of element faces (quad 4/8, triangle 3/6), closest-point projection
 * onto a face, face areas and outward normals -- shared by ties and contact. */
#include "fe.h"
#include "fe_impl.h"

#include <math.h>
#include <string.h>

/* Face shape functions on (r, s): quad (4/8 nodes, [-1,1]^2) or triangle (3/6, area coords). */
void fe_face_shape(int nn, double r, double s, double *N, double *dr, double *ds)
{
    if (nn == 4 || nn == 8) {
        static const double c[8][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {0, -1}, {1, 0}, {0, 1}, {-1, 0}};
        int a;
        for (a = 0; a < nn; a++) {
            double ra = c[a][0], sa = c[a][1];
            if (nn == 4 || a < 4) {
                double base = 0.25 * (1 + r * ra) * (1 + s * sa);
                N[a] = base;
                dr[a] = 0.25 * ra * (1 + s * sa);
                ds[a] = 0.25 * sa * (1 + r * ra);
                if (nn == 8) {
                    double q = r * ra + s * sa - 1;
                    N[a] = base * q;
                    dr[a] = 0.25 * ra * (1 + s * sa) * q + base * ra;
                    ds[a] = 0.25 * sa * (1 + r * ra) * q + base * sa;
                }
            } else if (ra == 0) {
                N[a] = 0.5 * (1 - r * r) * (1 + s * sa);
                dr[a] = -r * (1 + s * sa);
                ds[a] = 0.5 * (1 - r * r) * sa;
            } else {
                N[a] = 0.5 * (1 - s * s) * (1 + r * ra);
                dr[a] = 0.5 * (1 - s * s) * ra;
                ds[a] = -s * (1 + r * ra);
            }
        }
        return;
    }
    {
        double L[3] = {1 - r - s, r, s}, dLr[3] = {-1, 1, 0}, dLs[3] = {-1, 0, 1};
        int a;
        if (nn == 3) {
            for (a = 0; a < 3; a++) { N[a] = L[a]; dr[a] = dLr[a]; ds[a] = dLs[a]; }
            return;
        }
        for (a = 0; a < 3; a++) {
            N[a] = L[a] * (2 * L[a] - 1);
            dr[a] = (4 * L[a] - 1) * dLr[a];
            ds[a] = (4 * L[a] - 1) * dLs[a];
        }
        { /* mid-side 4:(1,2) 5:(2,3) 6:(3,1) */
            static const int mid[3][2] = {{0, 1}, {1, 2}, {2, 0}};
            for (a = 0; a < 3; a++) {
                int i = mid[a][0], j = mid[a][1];
                N[3 + a] = 4 * L[i] * L[j];
                dr[3 + a] = 4 * (dLr[i] * L[j] + L[i] * dLr[j]);
                ds[3 + a] = 4 * (dLs[i] * L[j] + L[i] * dLs[j]);
            }
        }
    }
}

/* Closest point of p on a face (Newton on the face coordinates, clamped); returns distance. */
double fe_face_project(const double *xf, int nn, const double *p, double *N)
{
    double r = nn == 3 || nn == 6 ? 1.0 / 3 : 0, s = r, dr[8], ds[8];
    int it, a;
    for (it = 0; it < 30; it++) {
        double x[3] = {0, 0, 0}, tr[3] = {0, 0, 0}, ts[3] = {0, 0, 0}, d[3], A, B, C, f1, f2, det, dR, dS;
        fe_face_shape(nn, r, s, N, dr, ds);
        for (a = 0; a < nn; a++) {
            int i;
            for (i = 0; i < 3; i++) {
                x[i] += N[a] * xf[3 * a + i];
                tr[i] += dr[a] * xf[3 * a + i];
                ts[i] += ds[a] * xf[3 * a + i];
            }
        }
        for (a = 0; a < 3; a++) d[a] = p[a] - x[a];
        A = tr[0] * tr[0] + tr[1] * tr[1] + tr[2] * tr[2];
        B = tr[0] * ts[0] + tr[1] * ts[1] + tr[2] * ts[2];
        C = ts[0] * ts[0] + ts[1] * ts[1] + ts[2] * ts[2];
        f1 = d[0] * tr[0] + d[1] * tr[1] + d[2] * tr[2];
        f2 = d[0] * ts[0] + d[1] * ts[1] + d[2] * ts[2];
        det = A * C - B * B;
        if (!(det > 0)) break;
        dR = (C * f1 - B * f2) / det;
        dS = (A * f2 - B * f1) / det;
        r += dR;
        s += dS;
        if (nn == 4 || nn == 8) {
            r = r < -1 ? -1 : r > 1 ? 1 : r;
            s = s < -1 ? -1 : s > 1 ? 1 : s;
        } else {
            if (r < 0) r = 0;
            if (s < 0) s = 0;
            if (r + s > 1) { double t = r + s; r /= t; s /= t; }
        }
        if (fabs(dR) + fabs(dS) < 1e-12) break;
    }
    fe_face_shape(nn, r, s, N, dr, ds);
    {
        double x[3] = {0, 0, 0};
        int i;
        for (a = 0; a < nn; a++)
            for (i = 0; i < 3; i++) x[i] += N[a] * xf[3 * a + i];
        return sqrt((p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) +
                    (p[2] - x[2]) * (p[2] - x[2]));
    }
}


double fe_face_area_normal(const fe_mesh *m, fe_int e, int face, double *n_out)
{
    fe_int fn[8];
    int nn = fe_face_nodes(m, e, face, fn), c = nn == 8 || nn == 4 ? 4 : 3, a, k;
    double area = 0, nrm[3] = {0, 0, 0}, cf[3] = {0, 0, 0}, ce[3] = {0, 0, 0}, d;
    fe_int q;
    if (nn < 0) return 0;
    /* corners: a fan of triangles from corner 0 (flat or mildly warped faces) */
    for (a = 1; a + 1 < c; a++) {
        const double *p0 = m->x + 3 * fn[0], *p1 = m->x + 3 * fn[a], *p2 = m->x + 3 * fn[a + 1];
        double u[3], v[3], w[3];
        for (k = 0; k < 3; k++) { u[k] = p1[k] - p0[k]; v[k] = p2[k] - p0[k]; }
        w[0] = u[1] * v[2] - u[2] * v[1];
        w[1] = u[2] * v[0] - u[0] * v[2];
        w[2] = u[0] * v[1] - u[1] * v[0];
        for (k = 0; k < 3; k++) nrm[k] += 0.5 * w[k];
    }
    area = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    /* outward: away from the element's centroid */
    for (a = 0; a < c; a++)
        for (k = 0; k < 3; k++) cf[k] += m->x[3 * fn[a] + k] / c;
    for (q = m->eptr[e]; q < m->eptr[e + 1]; q++)
        for (k = 0; k < 3; k++) ce[k] += m->x[3 * m->conn[q] + k] / (double)(m->eptr[e + 1] - m->eptr[e]);
    d = 0;
    for (k = 0; k < 3; k++) d += nrm[k] * (cf[k] - ce[k]);
    for (k = 0; k < 3; k++) n_out[k] = (d < 0 ? -1 : 1) * (area > 0 ? nrm[k] / area : 0);
    return area;
}

fe_int fe_surface_closest(const fe_mesh *m, const fe_surface *ms, const double *x, double *dist,
                          double *N, fe_int *fn, int *nn)
{
    fe_int f, best = -1, tfn[8];
    double bestd = HUGE_VAL, tN[8], xf[24];
    for (f = 0; f < ms->n; f++) {
        int n = fe_face_nodes(m, ms->faces[f].elem, ms->faces[f].face, tfn), a;
        double d;
        for (a = 0; a < n; a++) memcpy(xf + 3 * a, m->x + 3 * tfn[a], 3 * sizeof(double));
        d = fe_face_project(xf, n, x, tN);
        if (d < bestd) {
            bestd = d;
            best = f;
            *nn = n;
            memcpy(N, tN, sizeof tN);
            memcpy(fn, tfn, sizeof tfn);
        }
    }
    *dist = bestd;
    return best;
}
