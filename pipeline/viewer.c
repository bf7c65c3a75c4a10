/* viewer.c: the 3-D viewer's data and page. A CEA run's viewer_data.js ("squeal.viewer/1") holds
 * the solids' outer surface per section, the contact pressure on it and every unstable complex
 * mode's shape there; the page (the run report's section, or squeal cea's viewer.html) draws them
 * with three.js (Debian libjs-three, copied beside the page) and the viewer's own script
 * (report/viewer.js, built into the program), so it works offline, opened as a file.
 *
 * viewer_data.js sets window.squealViewerData to an object: parts [{name, nv, nt, pos, cp, idx}],
 * centre_m (positions are relative to it), size_m (the bounding box's diagonal), pmax (Pa), mu,
 * modes [{mu_index, mu, id, freq_hz, real_per_s, damping_ratio, off[part], scale[part]}], and then
 * its data, the binary in base64 (little-endian): per part float32 pos[3 nv] (m), float32 cp[nv] (CPRESS,
 * Pa), uint32 idx[3 nt] (triangles, counter-clockwise seen from outside); per mode and part int8
 * q[6 nv] (re x y z, im x y z), the shape = q / 127 * scale[part], the mode normalised to a largest
 * component of modulus 1. The byte offsets are the objects' pos, cp, idx and off. */
#include "pl_impl.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

extern const char pl_viewer_js[]; /* report/viewer.js (build/gen/viewer_js.c) */

static void b64(sq_buf *out, const unsigned char *p, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char q[4];
    size_t i;
    for (i = 0; i + 2 < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (unsigned)p[i + 1] << 8 | p[i + 2];
        q[0] = tab[v >> 18], q[1] = tab[v >> 12 & 63], q[2] = tab[v >> 6 & 63], q[3] = tab[v & 63];
        sq_buf_append(out, q, 4);
    }
    if (i < n) {
        unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0);
        q[0] = tab[v >> 18], q[1] = tab[v >> 12 & 63], q[2] = i + 1 < n ? tab[v >> 6 & 63] : '=', q[3] = '=';
        sq_buf_append(out, q, 4);
    }
}

/* the binary grows by n bytes at 4-byte alignment: its offset, or -1 (no memory) */
static long grow(unsigned char **bin, size_t *len, size_t *cap, size_t n)
{
    size_t at = (*len + 3) & ~(size_t)3;
    if (at + n > *cap) {
        size_t c = *cap ? *cap : 1 << 16;
        unsigned char *nb;
        while (c < at + n) c *= 2;
        if (!(nb = sq_realloc(*bin, c))) return -1;
        *bin = nb;
        *cap = c;
    }
    memset(*bin + *len, 0, at + n - *len);
    *len = at + n;
    return (long)at;
}

typedef struct vpart {
    int sec;
    fe_int t0, nt, nv;
    fe_int *node; /* [nv] mesh indices of its vertices */
    fe_int *sidx; /* [nv] their index in the skin's node list (the shapes' order) */
    long pos, cp, idx;
} vpart;

int pl_viewer_data(const char *dir, const fe_cea_study *s, const fe_cea_run *r, sq_error *err)
{
    const fe_mesh *m = s->base.mesh;
    const fe_skin *sk = &r->skin;
    vpart part[FE_MAX_ESETS * 4];
    fe_int *local = NULL, t, v;
    double *press = NULL, lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, ctr[3], pmax = 0;
    unsigned char *bin = NULL;
    size_t len = 0, cap = 0;
    sq_json j;
    sq_buf out;
    char path[4096];
    int np = 0, p, i, k, d, rc = SQ_OK;
    const int maxp = (int)(sizeof part / sizeof part[0]);
    if (sk->nt == 0) return SQ_OK;
    sq_json_init(&j);
    sq_buf_init(&out);
    memset(part, 0, sizeof part);
    local = sq_malloc((size_t)m->nn * sizeof *local);
    press = sq_calloc((size_t)m->nn, sizeof *press);
    if (!local || !press) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    for (v = 0; v < m->nn; v++) local[v] = -1;
    for (i = 0; i < r->cs.np; i++) {
        press[r->cs.pairs[i].slave] = r->contact.pressure[i];
        pmax = fmax(pmax, r->contact.pressure[i]);
    }
    for (v = 0; v < sk->nn; v++)
        for (d = 0; d < 3; d++) {
            lo[d] = fmin(lo[d], m->x[3 * sk->node[v] + d]);
            hi[d] = fmax(hi[d], m->x[3 * sk->node[v] + d]);
        }
    for (d = 0; d < 3; d++) ctr[d] = 0.5 * (lo[d] + hi[d]);
    for (t = 0; t < sk->nt;) { /* the parts: runs of one section */
        vpart *a = &part[np];
        if (np == maxp) {
            rc = sq_error_set(err, SQ_ERR_INPUT, m->path, 0, 0, NULL, NULL, NULL, "more than %d solid sections to draw", maxp);
            goto done;
        }
        a->sec = sk->part[t];
        a->t0 = t;
        while (t < sk->nt && sk->part[t] == a->sec) t++;
        a->nt = t - a->t0;
        np++;
    }
    for (p = 0; p < np && rc == SQ_OK; p++) { /* positions, pressures, triangles */
        vpart *a = &part[p];
        float *xf, *cf;
        uint32_t *ix;
        a->node = sq_malloc(3 * (size_t)a->nt * sizeof *a->node);
        a->sidx = sq_malloc(3 * (size_t)a->nt * sizeof *a->sidx);
        if (!a->node || !a->sidx) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); break; }
        for (t = a->t0; t < a->t0 + a->nt; t++)
            for (k = 0; k < 3; k++) {
                fe_int n = sk->tri[3 * t + k];
                if (local[n] < 0) { local[n] = a->nv; a->node[a->nv++] = n; }
            }
        for (v = 0; v < a->nv; v++) { /* its index in the skin's node list (ascending: bisect) */
            fe_int l = 0, u = sk->nn - 1;
            while (l < u) {
                fe_int mid = (l + u) / 2;
                if (sk->node[mid] < a->node[v]) l = mid + 1;
                else u = mid;
            }
            a->sidx[v] = l;
        }
        if ((a->pos = grow(&bin, &len, &cap, 12 * (size_t)a->nv)) < 0 || (a->cp = grow(&bin, &len, &cap, 4 * (size_t)a->nv)) < 0 ||
            (a->idx = grow(&bin, &len, &cap, 12 * (size_t)a->nt)) < 0) {
            rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
            break;
        }
        xf = (float *)(void *)(bin + a->pos);
        cf = (float *)(void *)(bin + a->cp);
        ix = (uint32_t *)(void *)(bin + a->idx);
        for (v = 0; v < a->nv; v++) {
            for (d = 0; d < 3; d++) xf[3 * v + d] = (float)(m->x[3 * a->node[v] + d] - ctr[d]);
            cf[v] = (float)press[a->node[v]];
        }
        for (t = 0; t < a->nt; t++)
            for (k = 0; k < 3; k++) ix[3 * t + k] = (uint32_t)local[sk->tri[3 * (a->t0 + t) + k]];
        for (v = 0; v < a->nv; v++) local[a->node[v]] = -1;
    }
    if (rc != SQ_OK) goto done;
    sq_json_object_begin(&j, NULL);
    sq_json_header(&j, "squeal.viewer/1");
    sq_json_nums(&j, "centre_m", ctr, 3);
    sq_json_num(&j, "size_m", sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2])));
    sq_json_num(&j, "pmax", pmax);
    sq_json_nums(&j, "mu", s->mu, (size_t)r->nmu);
    sq_json_array_begin(&j, "parts");
    for (p = 0; p < np; p++) {
        sq_json_object_begin(&j, NULL);
        sq_json_str(&j, "name", m->sec[part[p].sec].elset);
        sq_json_int(&j, "nv", (long)part[p].nv);
        sq_json_int(&j, "nt", (long)part[p].nt);
        sq_json_int(&j, "pos", part[p].pos);
        sq_json_int(&j, "cp", part[p].cp);
        sq_json_int(&j, "idx", part[p].idx);
        sq_json_object_end(&j);
    }
    sq_json_array_end(&j);
    sq_json_array_begin(&j, "modes");
    for (i = 0; i < r->nmu && rc == SQ_OK; i++)
        for (k = 0; k < r->vw_count[i] && rc == SQ_OK; k++) {
            const fe_cea_mode *cm = &r->cmodes[i][r->vw_k[i][k]];
            const float complex *sh = r->vw_shape[i] + (size_t)k * 3 * (size_t)sk->nn;
            double off[FE_MAX_ESETS * 4], scale[FE_MAX_ESETS * 4];
            for (p = 0; p < np; p++) {
                long at = grow(&bin, &len, &cap, 6 * (size_t)part[p].nv);
                signed char *q;
                double big = 0;
                if (at < 0) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); break; }
                q = (signed char *)(bin + at);
                for (v = 0; v < part[p].nv; v++)
                    for (d = 0; d < 3; d++) {
                        float complex z = sh[3 * part[p].sidx[v] + d];
                        big = fmax(big, fmax(fabsf(crealf(z)), fabsf(cimagf(z))));
                    }
                for (v = 0; v < part[p].nv; v++)
                    for (d = 0; d < 3; d++) {
                        float complex z = sh[3 * part[p].sidx[v] + d];
                        q[6 * v + d] = (signed char)lrint(big > 0 ? 127 * crealf(z) / big : 0);
                        q[6 * v + 3 + d] = (signed char)lrint(big > 0 ? 127 * cimagf(z) / big : 0);
                    }
                off[p] = (double)at;
                scale[p] = big;
            }
            if (rc != SQ_OK) break;
            sq_json_object_begin(&j, NULL);
            sq_json_int(&j, "mu_index", i);
            sq_json_num(&j, "mu", s->mu[i]);
            sq_json_int(&j, "id", cm->id);
            sq_json_num(&j, "freq_hz", cm->freq_hz);
            sq_json_num(&j, "real_per_s", cm->real_per_s);
            sq_json_num(&j, "damping_ratio", cm->damping_ratio);
            sq_json_nums(&j, "off", off, (size_t)np);
            sq_json_nums(&j, "scale", scale, (size_t)np);
            sq_json_object_end(&j);
        }
    if (rc != SQ_OK) goto done;
    sq_json_array_end(&j);
    sq_json_int(&j, "bytes", (long)len);
    sq_json_object_end(&j);
    if (!sq_json_text(&j)) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    sq_buf_puts(&out, "/* squeal.viewer/1: the 3-D viewer's data of this CEA (pipeline/viewer.c) */\nwindow.squealViewerData = ");
    sq_buf_puts(&out, sq_json_text(&j));
    sq_buf_puts(&out, ";\nwindow.squealViewerData.data = \"");
    b64(&out, bin, len);
    sq_buf_puts(&out, "\";\n");
    if (out.failed) { rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL); goto done; }
    if ((rc = sq_path_join(path, sizeof path, dir, "viewer_data.js", err)) == SQ_OK) rc = sq_file_write_atomic(path, out.data, out.len, err);
done:
    for (p = 0; p < maxp; p++) {
        sq_free(part[p].node);
        sq_free(part[p].sidx);
    }
    sq_free(local);
    sq_free(press);
    sq_free(bin);
    sq_json_free(&j);
    sq_buf_free(&out);
    return rc;
}

/* copies src to dst (whole, atomically) */
static int copy_file(const char *src, const char *dst, sq_error *err)
{
    FILE *f = fopen(src, "rb");
    sq_buf b;
    char chunk[65536];
    size_t n;
    int rc;
    if (!f)
        return sq_error_set(err, SQ_ERR_IO, src, 0, 0, "pipeline.three_js_dir", NULL, "three.js (Debian libjs-three)", "%s",
                            strerror(errno));
    sq_buf_init(&b);
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) sq_buf_append(&b, chunk, n);
    rc = ferror(f) ? sq_error_set(err, SQ_ERR_IO, src, 0, 0, NULL, NULL, NULL, "read error") : SQ_OK;
    fclose(f);
    if (rc == SQ_OK && b.failed) rc = sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL);
    if (rc == SQ_OK) rc = sq_file_write_atomic(dst, b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}

int pl_viewer_assets(const char *dir, const char *three_dir, sq_error *err)
{
    static const char *const from[2] = {"three.min.js", "examples/js/controls/OrbitControls.js"};
    static const char *const to[2] = {"three.min.js", "OrbitControls.js"};
    char vdir[4096], src[4096], dst[4200];
    int i, rc;
    if (!three_dir || !*three_dir) three_dir = PL_THREE_JS_DIR;
    if ((rc = sq_path_join(vdir, sizeof vdir, dir, "viewer", err)) != SQ_OK || (rc = sq_mkdir_p(vdir, err)) != SQ_OK) return rc;
    if ((rc = sq_path_join(dst, sizeof dst, vdir, "squeal_viewer.js", err)) != SQ_OK ||
        (rc = sq_file_write_atomic(dst, pl_viewer_js, strlen(pl_viewer_js), err)) != SQ_OK)
        return rc;
    for (i = 0; i < 2; i++) {
        if ((rc = sq_path_join(src, sizeof src, three_dir, from[i], err)) != SQ_OK ||
            (rc = sq_path_join(dst, sizeof dst, vdir, to[i], err)) != SQ_OK || (rc = copy_file(src, dst, err)) != SQ_OK)
            return rc;
    }
    return SQ_OK;
}

/* text as a JavaScript string inside an HTML script element: quoted, with ", \\, < and control
 * bytes as \\u escapes */
static void js_string(sq_buf *h, const char *text)
{
    const unsigned char *c;
    sq_buf_puts(h, "\"");
    for (c = (const unsigned char *)text; *c; c++) {
        if (*c == '"' || *c == '\\' || *c == '<' || *c < 0x20) sq_buf_printf(h, "\\u%04x", *c);
        else sq_buf_append(h, (const char *)c, 1);
    }
    sq_buf_puts(h, "\"");
}

void pl_viewer_section(sq_buf *h, const char *const *names, const char *const *srcs, int n, const char *assets)
{
    int i;
    sq_buf_printf(h,
                  "<div id=\"sqv\" class=\"sqv\">\n"
                  "<div class=\"sqv-bar\"><label>case <select id=\"sqv-case\"></select></label> "
                  "<label>&mu; <select id=\"sqv-mu\"></select></label> <label>mode <select id=\"sqv-mode\"></select></label> "
                  "<label>amplitude <input id=\"sqv-amp\" type=\"range\" min=\"0\" max=\"20\" step=\"0.5\" value=\"4\"></label> "
                  "<label><input id=\"sqv-play\" type=\"checkbox\" checked> animate</label> "
                  "<label>colour <select id=\"sqv-colour\"><option value=\"pressure\">contact pressure</option>"
                  "<option value=\"motion\">|&phi;| of the mode</option></select></label> "
                  "<button id=\"sqv-full\" type=\"button\">full window</button></div>\n"
                  "<div class=\"sqv-bar\" id=\"sqv-parts\"></div>\n"
                  "<div class=\"sqv-view\"><canvas id=\"sqv-canvas\"></canvas><div id=\"sqv-legend\"></div></div>\n"
                  "<div class=\"sqv-bar\"><span id=\"sqv-info\"></span> <span id=\"sqv-status\">loading the viewer&hellip;</span></div>\n"
                  "</div>\n<script>window.squealViewerConfig = {cases: [");
    for (i = 0; i < n; i++) {
        sq_buf_puts(h, i ? ", {name: " : "{name: ");
        js_string(h, names[i]);
        sq_buf_puts(h, ", src: ");
        js_string(h, srcs[i]);
        sq_buf_puts(h, "}");
    }
    sq_buf_printf(h, "]};</script>\n<script src=\"%s/three.min.js\"></script>\n<script src=\"%s/OrbitControls.js\"></script>\n"
                     "<script src=\"%s/squeal_viewer.js\"></script>\n",
                  assets, assets, assets);
}

const char *pl_viewer_css(void)
{
    return ".sqv{border:1px solid #bbb;padding:4px;margin:8px 0;background:#fafafa}"
           ".sqv-bar{font-size:13px;margin:3px 0}.sqv-bar label{margin-right:10px}"
           ".sqv-view{position:relative;width:100%;height:560px}#sqv-canvas{width:100%;height:100%;display:block}"
           "#sqv-legend{position:absolute;right:8px;top:8px;font-size:12px;background:rgba(255,255,255,.8);padding:4px}"
           ".sqv.full{position:fixed;left:0;top:0;right:0;bottom:0;z-index:10;margin:0;display:flex;flex-direction:column}"
           ".sqv.full .sqv-view{flex:1;height:auto}\n";
}

int pl_viewer_page(const char *dir, const char *title, sq_error *err)
{
    const char *name = "this run", *src = "viewer_data.js";
    char path[4096];
    sq_buf h;
    int rc;
    sq_buf_init(&h);
    sq_buf_printf(&h, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%s: 3-D view</title><style>"
                      "body{font-family:sans-serif;margin:8px}%s</style></head><body>\n<h1>%s: contact pressure and the "
                      "unstable complex modes</h1>\n",
                  title, pl_viewer_css(), title);
    pl_viewer_section(&h, &name, &src, 1, "viewer");
    sq_buf_puts(&h, "</body></html>\n");
    rc = h.failed ? sq_error_set(err, SQ_ERR_NOMEM, NULL, 0, 0, NULL, NULL, NULL, NULL) : SQ_OK;
    if (rc == SQ_OK && (rc = sq_path_join(path, sizeof path, dir, "viewer.html", err)) == SQ_OK)
        rc = sq_file_write_atomic(path, h.data, h.len, err);
    sq_buf_free(&h);
    return rc;
}
