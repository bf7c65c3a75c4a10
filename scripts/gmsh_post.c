/* gmsh_post.c: turns a Gmsh .inp export into a mesh squeal and CalculiX read as it is.
 *
 *   gmsh_post IN.inp OUT.inp
 *
 * - solids only: C3D4, C3D10 as they are; C3D8 and the 20-node hexahedra Gmsh writes with
 *   Mesh.SecondOrderIncomplete become C3D8I on their eight corners (the mid-side nodes, then
 *   unused, are dropped); Gmsh's surface and line elements are dropped;
 * - every element set of solids (Gmsh's physical volumes) is kept;
 * - every node set named F_<NAME> (a physical surface) is kept on the remaining nodes and also
 *   written as an element-face surface *SURFACE, NAME=<NAME>: the exterior faces (S1..S6) of the
 *   solids whose corner nodes all lie in the set.
 * A build tool: errors go to stderr with the file and line, and the output is written to a
 * temporary file renamed into place only when complete. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <ctype.h>

typedef struct { long label; double x[3]; } node;
typedef struct { long label; int type; long n[10]; } elem; /* type 4, 10 (tet) or 8 (hex) */
typedef struct { char name[80]; long *v; int n, cap; int is_node; } set;

static node *nodes; static long nn, capn;
static elem *elems; static long ne, cape;
static set *sets; static int ns, caps;
static const char *in_path;
static long in_line;

static void die(const char *msg)
{
    fprintf(stderr, "gmsh_post: %s:%ld: %s\n", in_path, in_line, msg);
    exit(1);
}

static void *grow(void *p, long *cap, long need, size_t size)
{
    if (need <= *cap) return p;
    *cap = need * 2 + 64;
    p = realloc(p, (size_t)*cap * size);
    if (!p) die("out of memory");
    return p;
}

static void push(set *s, long v)
{
    if (s->n == s->cap) {
        long c = s->cap;
        s->v = grow(s->v, &c, s->n + 1, sizeof *s->v);
        s->cap = (int)c;
    }
    s->v[s->n++] = v;
}

/* the value of PARAM= in a keyword line (case-insensitive), copied into out */
static int param(const char *line, const char *key, char *out, size_t size)
{
    const char *p = line;
    size_t k = strlen(key);
    while ((p = strchr(p, ',')) != NULL) {
        p++;
        while (*p == ' ') p++;
        if (!strncasecmp(p, key, k) && p[k] == '=') {
            size_t i = 0;
            p += k + 1;
            while (*p && *p != ',' && *p != '\n' && *p != '\r' && i + 1 < size) out[i++] = *p++;
            while (i > 0 && out[i - 1] == ' ') i--;
            out[i] = 0;
            return 1;
        }
    }
    return 0;
}

/* the integers of a data line; returns the count */
static int ints(const char *line, long *v, int max)
{
    int n = 0;
    const char *p = line;
    while (*p && n < max) {
        char *end;
        long x;
        while (*p == ' ' || *p == ',' || *p == '\t') p++;
        if (!*p || *p == '\n' || *p == '\r') break;
        x = strtol(p, &end, 10);
        if (end == p) die("expected an integer");
        v[n++] = x;
        p = end;
    }
    return n;
}

static long *node_index; /* label -> index + 1 */
static long max_label;

static long nidx(long label)
{
    if (label < 1 || label > max_label || !node_index[label]) die("element refers to an unknown node");
    return node_index[label] - 1;
}

static void read_input(FILE *f)
{
    char line[4096], kw[32] = "";
    int etype = 0, gmsh_nodes = 0; /* nodes per element line group of the current *ELEMENT */
    set *cur = NULL;
    long pend[32];
    int npend = 0;
    while (fgets(line, sizeof line, f)) {
        in_line++;
        if (line[0] == '*' && line[1] == '*') continue;
        if (line[0] == '*') {
            char t[32];
            if (npend) die("element data cut short");
            cur = NULL;
            etype = 0;
            if (!strncasecmp(line, "*NODE", 5) && (line[5] == '\n' || line[5] == '\r' || line[5] == ',')) {
                strcpy(kw, "NODE");
            } else if (!strncasecmp(line, "*ELEMENT", 8)) {
                strcpy(kw, "ELEMENT");
                if (!param(line, "type", t, sizeof t)) die("*ELEMENT without type");
                if (!strcasecmp(t, "C3D4")) etype = 4, gmsh_nodes = 4;
                else if (!strcasecmp(t, "C3D10")) etype = 10, gmsh_nodes = 10;
                else if (!strcasecmp(t, "C3D8")) etype = 8, gmsh_nodes = 8;
                else if (!strcasecmp(t, "C3D20")) etype = 8, gmsh_nodes = 20;
                else etype = -1; /* surfaces and lines: skipped */
            } else if (!strncasecmp(line, "*ELSET", 6) || !strncasecmp(line, "*NSET", 5)) {
                int isn = line[1] == 'N' || line[1] == 'n';
                strcpy(kw, "SET");
                if (ns == caps) {
                    long c = caps;
                    sets = grow(sets, &c, ns + 1, sizeof *sets);
                    caps = (int)c;
                }
                cur = &sets[ns++];
                memset(cur, 0, sizeof *cur);
                cur->is_node = isn;
                if (!param(line, isn ? "NSET" : "ELSET", cur->name, sizeof cur->name)) die("set without a name");
            } else {
                strcpy(kw, "OTHER");
            }
            continue;
        }
        if (!strcmp(kw, "NODE")) {
            node *q;
            char *end;
            nodes = grow(nodes, &capn, nn + 1, sizeof *nodes);
            q = &nodes[nn++];
            q->label = strtol(line, &end, 10);
            if (sscanf(end, " , %lf , %lf , %lf", &q->x[0], &q->x[1], &q->x[2]) != 3) die("bad *NODE line");
            if (q->label > max_label) max_label = q->label;
        } else if (!strcmp(kw, "ELEMENT") && etype > 0) {
            int k = ints(line, pend + npend, 32 - npend);
            npend += k;
            if (npend > 1 + gmsh_nodes) die("too many nodes on an element");
            if (npend == 1 + gmsh_nodes) {
                elem *el;
                int a;
                elems = grow(elems, &cape, ne + 1, sizeof *elems);
                el = &elems[ne++];
                el->label = pend[0];
                el->type = etype;
                for (a = 0; a < etype; a++) el->n[a] = pend[1 + a];
                npend = 0;
            }
        } else if (!strcmp(kw, "SET") && cur) {
            long v[64];
            int k = ints(line, v, 64), a;
            for (a = 0; a < k; a++) push(cur, v[a]);
        }
    }
}

/* Abaqus face numbering (corner nodes, 1-based in the element) */
static const int hex_faces[6][4] = {{1, 2, 3, 4}, {5, 8, 7, 6}, {1, 5, 6, 2}, {2, 6, 7, 3}, {3, 7, 8, 4}, {4, 8, 5, 1}};
static const int tet_faces[4][3] = {{1, 2, 3}, {1, 4, 2}, {2, 4, 3}, {3, 4, 1}};

typedef struct { long k[4]; long e; int f; } facekey;

static int cmp_key(const void *a, const void *b)
{
    const facekey *x = a, *y = b;
    int i;
    for (i = 0; i < 4; i++)
        if (x->k[i] != y->k[i]) return x->k[i] < y->k[i] ? -1 : 1;
    return 0;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

static int face_nodes(const elem *el, int f, long *out)
{
    int a, k = el->type == 8 ? 4 : 3;
    for (a = 0; a < k; a++) out[a] = el->n[(el->type == 8 ? hex_faces[f][a] : tet_faces[f][a]) - 1];
    return k;
}

static unsigned char *used, *mark;
static facekey *keys;

/* everything main allocated (the process ends anyway; the sanitizer build checks the count) */
static int release(int rc)
{
    int k;
    for (k = 0; k < ns; k++) free(sets[k].v);
    free(sets);
    free(nodes);
    free(elems);
    free(node_index);
    free(used);
    free(mark);
    free(keys);
    return rc;
}

int main(int argc, char **argv)
{
    FILE *f, *o;
    char tmp[4096];
    long i, nf = 0;
    int s;
    if (argc != 3) {
        fprintf(stderr, "usage: gmsh_post IN.inp OUT.inp\n");
        return 2;
    }
    in_path = argv[1];
    if (!(f = fopen(in_path, "r"))) { perror(in_path); return 1; }
    read_input(f);
    fclose(f);
    if (!ne) die("no solid elements");
    node_index = calloc((size_t)max_label + 1, sizeof *node_index);
    used = calloc((size_t)nn + 1, 1);
    mark = calloc((size_t)nn + 1, 1);
    keys = malloc((size_t)ne * 6 * sizeof *keys);
    if (!node_index || !used || !mark || !keys) die("out of memory");
    for (i = 0; i < nn; i++) node_index[nodes[i].label] = i + 1;
    for (i = 0; i < ne; i++) {
        int a, fc = elems[i].type == 8 ? 6 : 4;
        for (a = 0; a < elems[i].type; a++) used[nidx(elems[i].n[a])] = 1;
        for (a = 0; a < fc; a++) { /* exterior faces: the sorted corner labels occur once */
            facekey *q = &keys[nf++];
            int k = face_nodes(&elems[i], a, q->k);
            if (k == 3) q->k[3] = -1;
            qsort(q->k, (size_t)k, sizeof *q->k, cmp_long);
            q->e = i;
            q->f = a;
        }
    }
    qsort(keys, (size_t)nf, sizeof *keys, cmp_key);

    snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
    if (!(o = fopen(tmp, "w"))) { perror(tmp); return release(1); }
    fprintf(o, "** written by gmsh_post from %s: solids (hexahedra as C3D8I), element sets of the\n"
               "** physical volumes, node sets and element-face surfaces of the F_* physical surfaces\n", in_path);
    fprintf(o, "*NODE\n");
    for (i = 0; i < nn; i++)
        if (used[i]) fprintf(o, "%ld, %.13g, %.13g, %.13g\n", nodes[i].label, nodes[i].x[0], nodes[i].x[1], nodes[i].x[2]);
    for (s = 0; s < 3; s++) { /* one *ELEMENT block per type */
        static const int types[3] = {4, 10, 8};
        static const char *names[3] = {"C3D4", "C3D10", "C3D8I"};
        int any = 0, a;
        for (i = 0; i < ne; i++) {
            if (elems[i].type != types[s]) continue;
            if (!any++) fprintf(o, "*ELEMENT, TYPE=%s\n", names[s]);
            fprintf(o, "%ld", elems[i].label);
            for (a = 0; a < elems[i].type; a++) fprintf(o, ", %ld", elems[i].n[a]);
            fprintf(o, "\n");
        }
    }
    for (s = 0; s < ns; s++) {
        set *st = &sets[s];
        int a, col = 0;
        if (!st->is_node) { /* element sets of solids only */
            long e0 = st->n ? st->v[0] : -1, found = 0;
            for (i = 0; i < ne && !found; i++) found = elems[i].label == e0;
            if (!found) continue;
            fprintf(o, "*ELSET, ELSET=%s\n", st->name);
            for (a = 0; a < st->n; a++) fprintf(o, "%ld%s", st->v[a], (++col % 10 == 0 || a + 1 == st->n) ? "\n" : ", ");
            continue;
        }
        fprintf(o, "*NSET, NSET=%s\n", st->name);
        memset(mark, 0, (size_t)nn + 1);
        for (a = 0; a < st->n; a++) {
            long q = nidx(st->v[a]);
            mark[q] = 1;
            if (used[q]) fprintf(o, "%ld%s", st->v[a], (++col % 10 == 0) ? "\n" : ", ");
        }
        if (col % 10) fprintf(o, "\n");
        if (strncmp(st->name, "F_", 2) == 0) {
            long nface = 0, j;
            fprintf(o, "*SURFACE, NAME=%s, TYPE=ELEMENT\n", st->name + 2);
            for (j = 0; j < nf; j++) {
                int ext = (j == 0 || cmp_key(&keys[j - 1], &keys[j])) && (j + 1 == nf || cmp_key(&keys[j], &keys[j + 1]));
                long fn[4];
                int k, all = 1, b;
                if (!ext) continue;
                k = face_nodes(&elems[keys[j].e], keys[j].f, fn);
                for (b = 0; b < k; b++) all &= mark[nidx(fn[b])];
                if (!all) continue;
                fprintf(o, "%ld, S%d\n", elems[keys[j].e].label, keys[j].f + 1);
                nface++;
            }
            if (!nface) {
                fprintf(stderr, "gmsh_post: %s: physical surface %s has no solid face\n", in_path, st->name);
                fclose(o);
                remove(tmp);
                return release(1);
            }
        }
    }
    if (fclose(o) != 0 || rename(tmp, argv[2]) != 0) { perror(argv[2]); remove(tmp); return release(1); }
    return release(0);
}
