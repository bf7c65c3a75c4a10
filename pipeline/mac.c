/* mac.c: the MAC matrix (seed 001 eq. 8, mass-weighted at the tracking points) between the
 * complex modes of two finished CEA runs (case directories of squeal run, or squeal cea --out
 * directories) at each mu they share: per mu a CSV matrix and a picture, and mac.json with each
 * mode of the first run's best match in the second; or between a run's modes and a measured
 * operating deflection shape (pipeline/ods.c). */
#include "pl_impl.h"
#include "../report/rp.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* dir/modes_shapes.bin, or the file itself */
static int shapes_of(const char *p, pl_shapes *sh, sq_error *err)
{
    struct stat st;
    char path[4200];
    int rc;
    if (stat(p, &st) == 0 && S_ISDIR(st.st_mode)) {
        if ((rc = sq_pathf(path, sizeof path, err, "%s/modes_shapes.bin", p)) != SQ_OK) return rc;
        return pl_shapes_read(path, sh, err);
    }
    return pl_shapes_read(p, sh, err);
}

/* The matrix as a picture: one uniform square per pair (rows: a's modes, columns: b's). */
static int mac_png(const char *path, const char *title, const double *mac, int na, int nb, sq_error *err)
{
    size_t nc = (size_t)na * (size_t)nb, c;
    double *x = sq_malloc(12 * (nc ? nc : 1) * sizeof *x), *y, *v;
    int (*q)[4] = sq_malloc((nc ? nc : 1) * sizeof *q), rc;
    rp_patches p;
    if (!x || !q) {
        sq_free(x);
        sq_free(q);
        return sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    }
    y = x + 4 * nc;
    v = y + 4 * nc;
    for (c = 0; c < nc; c++) {
        int j = (int)(c / (size_t)nb), k = (int)(c % (size_t)nb), d;
        for (d = 0; d < 4; d++) {
            x[4 * c + d] = k + 0.5 + (d == 1 || d == 2);
            y[4 * c + d] = j + 0.5 + (d >= 2);
            v[4 * c + d] = mac[c];
            q[c][d] = (int)(4 * c) + d;
        }
    }
    p = (rp_patches){title, "mode of the second run (by frequency)", "mode of the first run (by frequency)", "MAC", x, y,
                     v, (const int(*)[4])q, nc, 0};
    rc = rp_patch_plot(path, &p, 1, 800, 800, err);
    sq_free(x);
    sq_free(q);
    return rc;
}

/* The run's modes against a measured ODS, at every mu. */
static int mac_ods(const char *a, const pl_shapes *A, const char *b, const char *dir, const pl_frame *fr, sq_error *err)
{
    pl_ods o;
    sq_csv c, pts;
    sq_json j;
    char path[4300];
    int rc, i, k;
    double far = 0;
    if ((rc = pl_ods_read(b, A, fr, &o, err)) != SQ_OK) return rc;
    sq_csv_init(&pts, "row,point,node,x_m,y_m,z_m,direction,mesh_dir_x,mesh_dir_y,mesh_dir_z,distance_mm");
    for (k = 0; k < o.n; k++) {
        static const char *const dn[3] = {"x", "y", "z"};
        char d[4];
        snprintf(d, sizeof d, "%s%s", o.row[k].sign < 0 ? "-" : "", dn[o.row[k].dir]);
        sq_csv_num(&pts, k + 1);
        sq_csv_str(&pts, o.row[k].point);
        sq_csv_num(&pts, (double)A->label[o.row[k].at]);
        sq_csv_num(&pts, o.row[k].x[0]);
        sq_csv_num(&pts, o.row[k].x[1]);
        sq_csv_num(&pts, o.row[k].x[2]);
        sq_csv_str(&pts, d);
        sq_csv_num(&pts, o.row[k].u[0]);
        sq_csv_num(&pts, o.row[k].u[1]);
        sq_csv_num(&pts, o.row[k].u[2]);
        sq_csv_num(&pts, 1e3 * o.row[k].distance);
        sq_csv_endrow(&pts);
        far = fmax(far, o.row[k].distance);
    }
    snprintf(path, sizeof path, "%s/ods_points.csv", dir);
    rc = sq_csv_write(&pts, path, err);
    sq_csv_free(&pts);
    sq_csv_init(&c, "mu,mode_id,freq_hz,real_per_s,mac");
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, "squeal.mac/1");
    sq_json_str(&j, "first", a);
    sq_json_str(&j, "ods", b);
    sq_json_str(&j, "definition", "|a^H b|^2 / ((a^H a)(b^H b)) over the measured directions, each point at its nearest tracking point");
    sq_json_int(&j, "measured_directions", o.n);
    sq_json_num(&j, "largest_point_distance_m", far);
    sq_json_array_begin(&j, "mu");
    for (i = 0; rc == SQ_OK && i < A->nmu; i++) {
        double *mac = sq_malloc((size_t)(A->nmodes[i] ? A->nmodes[i] : 1) * sizeof *mac);
        int best = -1;
        if (!mac) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); break; }
        if ((rc = pl_ods_mac(&o, A, i, mac, err)) != SQ_OK) { sq_free(mac); break; }
        sq_json_object_begin(&j, NULL);
        sq_json_num(&j, "mu", A->mu[i]);
        sq_json_array_begin(&j, "modes");
        for (k = 0; k < A->nmodes[i]; k++) {
            sq_csv_num(&c, A->mu[i]);
            sq_csv_num(&c, A->id[i][k]);
            sq_csv_num(&c, A->freq[i][k]);
            sq_csv_num(&c, A->real[i][k]);
            sq_csv_num(&c, mac[k]);
            sq_csv_endrow(&c);
            if (best < 0 || mac[k] > mac[best]) best = k;
            sq_json_object_begin(&j, NULL);
            sq_json_int(&j, "mode_id", A->id[i][k]);
            sq_json_num(&j, "freq_hz", A->freq[i][k]);
            sq_json_num(&j, "real_per_s", A->real[i][k]);
            sq_json_num(&j, "mac", mac[k]);
            sq_json_object_end(&j);
        }
        sq_json_array_end(&j);
        if (best >= 0) {
            sq_json_int(&j, "best_mode_id", A->id[i][best]);
            sq_json_num(&j, "best_freq_hz", A->freq[i][best]);
            sq_json_num(&j, "best_mac", mac[best]);
        }
        sq_json_object_end(&j);
        sq_free(mac);
    }
    sq_json_array_end(&j);
    sq_json_object_end(&j);
    if (rc == SQ_OK) {
        snprintf(path, sizeof path, "%s/mac_ods.csv", dir);
        rc = sq_csv_write(&c, path, err);
    }
    if (rc == SQ_OK && !sq_json_text(&j)) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK) {
        snprintf(path, sizeof path, "%s/mac.json", dir);
        rc = sq_file_write_atomic(path, sq_json_text(&j), strlen(sq_json_text(&j)), err);
    }
    sq_json_free(&j);
    sq_csv_free(&c);
    pl_ods_free(&o);
    return rc;
}

static int is_csv(const char *p)
{
    size_t n = strlen(p);
    return n > 4 && !strcmp(p + n - 4, ".csv");
}

int pl_mac(const char *a, const char *b, const char *dir, const pl_frame *fr, double *min_diag, sq_error *err)
{
    pl_shapes A, B;
    sq_json j;
    int rc, i, k, q;
    char path[4300], title[256];
    memset(&A, 0, sizeof A);
    memset(&B, 0, sizeof B);
    *min_diag = NAN;
    if ((rc = shapes_of(a, &A, err)) != SQ_OK) return rc;
    if (is_csv(b)) {
        if ((rc = sq_mkdir_p(dir, err)) == SQ_OK) rc = mac_ods(a, &A, b, dir, fr, err);
        goto out;
    }
    if ((rc = shapes_of(b, &B, err)) != SQ_OK) goto out;
    if ((rc = sq_mkdir_p(dir, err)) != SQ_OK) goto out;
    sq_json_init(&j);
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, "squeal.mac/1");
    sq_json_str(&j, "first", a);
    sq_json_str(&j, "second", b);
    sq_json_str(&j, "definition", "|a^H W b|^2 / ((a^H W a)(b^H W b)), W the mass matrix's diagonal at the tracking points");
    sq_json_int(&j, "points", A.n);
    sq_json_array_begin(&j, "mu");
    for (i = 0; i < A.nmu && rc == SQ_OK; i++) {
        int ib = -1, na = A.nmodes[i], nb;
        double *mac;
        sq_csv c;
        for (k = 0; k < B.nmu; k++)
            if (fabs(B.mu[k] - A.mu[i]) <= 1e-12 * fmax(1, fabs(A.mu[i]))) ib = k;
        if (ib < 0) continue;
        nb = B.nmodes[ib];
        if (!(mac = sq_malloc((size_t)(na ? na : 1) * (size_t)(nb ? nb : 1) * sizeof *mac))) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            break;
        }
        if ((rc = pl_shapes_mac(&A, i, &B, ib, mac, err)) != SQ_OK) { sq_free(mac); break; }
        sq_csv_init(&c, "first_mode_id,first_freq_hz,second_mode_ids_by_column...");
        sq_csv_str(&c, "");
        sq_csv_str(&c, "");
        for (k = 0; k < nb; k++) sq_csv_num(&c, B.id[ib][k]);
        sq_csv_endrow(&c);
        for (q = 0; q < na; q++) {
            sq_csv_num(&c, A.id[i][q]);
            sq_csv_num(&c, A.freq[i][q]);
            for (k = 0; k < nb; k++) sq_csv_num(&c, mac[(size_t)q * nb + k]);
            sq_csv_endrow(&c);
        }
        snprintf(path, sizeof path, "%s/mac_mu%.4g.csv", dir, A.mu[i]);
        rc = sq_csv_write(&c, path, err);
        sq_csv_free(&c);
        snprintf(path, sizeof path, "%s/mac_mu%.4g.png", dir, A.mu[i]);
        snprintf(title, sizeof title, "MAC at mu = %.4g (%d x %d modes)", A.mu[i], na, nb);
        if (rc == SQ_OK) rc = mac_png(path, title, mac, na, nb, err);
        sq_json_object_begin(&j, NULL);
        sq_json_num(&j, "mu", A.mu[i]);
        sq_json_array_begin(&j, "best");
        for (q = 0; q < na; q++) {
            int best = -1;
            for (k = 0; k < nb; k++)
                if (best < 0 || mac[(size_t)q * nb + k] > mac[(size_t)q * nb + best]) best = k;
            if (na == nb && !strcmp(a, b) && (isnan(*min_diag) || mac[(size_t)q * nb + q] < *min_diag))
                *min_diag = mac[(size_t)q * nb + q];
            sq_json_object_begin(&j, NULL);
            sq_json_int(&j, "first_mode_id", A.id[i][q]);
            sq_json_num(&j, "first_freq_hz", A.freq[i][q]);
            sq_json_num(&j, "first_real_per_s", A.real[i][q]);
            if (best >= 0) {
                sq_json_int(&j, "second_mode_id", B.id[ib][best]);
                sq_json_num(&j, "second_freq_hz", B.freq[ib][best]);
                sq_json_num(&j, "second_real_per_s", B.real[ib][best]);
                sq_json_num(&j, "mac", mac[(size_t)q * nb + best]);
            }
            if (na == nb) sq_json_num(&j, "mac_same_index", mac[(size_t)q * nb + q]);
            sq_json_object_end(&j);
        }
        sq_json_array_end(&j);
        sq_json_object_end(&j);
        sq_free(mac);
    }
    sq_json_array_end(&j);
    sq_json_object_end(&j);
    if (rc == SQ_OK && !sq_json_text(&j)) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK) {
        snprintf(path, sizeof path, "%s/mac.json", dir);
        rc = sq_file_write_atomic(path, sq_json_text(&j), strlen(sq_json_text(&j)), err);
    }
    sq_json_free(&j);
out:
    pl_shapes_free(&A);
    pl_shapes_free(&B);
    return rc;
}
