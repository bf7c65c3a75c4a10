/* vec3.c: small 3-vector helpers shared by the multibody and bridge code. */
#include "sq.h"

#include <math.h>

void sq_v3_sub(const double *a, const double *b, double *c)
{
    c[0] = a[0] - b[0];
    c[1] = a[1] - b[1];
    c[2] = a[2] - b[2];
}

double sq_v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double sq_v3_norm(const double *a) { return sqrt(sq_v3_dot(a, a)); }

void sq_v3_cross(const double *a, const double *b, double *c)
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    c[0] = x;
    c[1] = y;
    c[2] = z;
}

void sq_rotvec_to_matrix(const double *th, double *R)
{
    double a = sq_v3_norm(th), k[3], c, s, v;
    int i, j;
    if (a < 1e-300) {
        for (i = 0; i < 9; i++) R[i] = (i % 4 == 0);
        return;
    }
    for (i = 0; i < 3; i++) k[i] = th[i] / a;
    c = cos(a);
    s = sin(a);
    v = 1 - c;
    /* R = c I + s [k]x + v k k^T */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) R[3 * i + j] = (i == j ? c : 0) + v * k[i] * k[j];
    R[1] -= s * k[2]; R[2] += s * k[1];
    R[3] += s * k[2]; R[5] -= s * k[0];
    R[6] -= s * k[1]; R[7] += s * k[0];
}

void sq_matrix_to_rotvec(const double *R, double *th)
{
    double tr = R[0] + R[4] + R[8], c = 0.5 * (tr - 1), a, w[3];
    w[0] = R[7] - R[5];
    w[1] = R[2] - R[6];
    w[2] = R[3] - R[1];
    if (c > 1) c = 1;
    if (c < -1) c = -1;
    a = acos(c);
    if (a < 1e-7) { /* small angle: th = w / 2 */
        th[0] = 0.5 * w[0];
        th[1] = 0.5 * w[1];
        th[2] = 0.5 * w[2];
        return;
    }
    {
        double s = sin(a);
        if (s > 1e-6) {
            int i;
            for (i = 0; i < 3; i++) th[i] = a * w[i] / (2 * s);
        } else { /* near pi: the axis from the diagonal */
            double k[3];
            int i;
            for (i = 0; i < 3; i++) k[i] = sqrt(fmax(0, (R[4 * i] + 1) / 2));
            if (w[0] < 0 && k[0] > 0) k[0] = -k[0];
            if (R[1] + R[3] < 0) k[1] = -k[1] * (k[0] >= 0 ? 1 : -1);
            if (R[2] + R[6] < 0) k[2] = -k[2] * (k[0] >= 0 ? 1 : -1);
            for (i = 0; i < 3; i++) th[i] = a * k[i];
        }
    }
}
