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
