/* vtu.c: ParaView VTU (XML, ASCII) of the solid elements with 3-component point fields. */
#include "fe.h"
#include "fe_impl.h"

#include <stdio.h>

static int vtk_type(int t)
{
    switch (t) {
    case FE_C3D4: return 10;
    case FE_C3D10: return 24;
    case FE_C3D8: case FE_C3D8I: return 12;
    case FE_C3D20: case FE_C3D20R: return 25; /* Abaqus and VTK share these node orders */
    default: return 0;
    }
}

int fe_vtu_write(const char *path, const fe_mesh *m, const fe_dofmap *map,
                 const fe_vtu_field *fields, int nfields, sq_error *err)
{
    sq_buf b;
    fe_int e, k, ncell = 0, off = 0, i;
    int f, rc;
    (void)map;
    for (e = 0; e < m->ne; e++)
        if (vtk_type(m->etype[e])) ncell++;
    sq_buf_init(&b);
    sq_buf_puts(&b, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
    sq_buf_printf(&b, "<Piece NumberOfPoints=\"%lld\" NumberOfCells=\"%lld\">\n", (long long)m->nn, (long long)ncell);
    sq_buf_puts(&b, "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (i = 0; i < m->nn; i++) sq_buf_printf(&b, "%.9g %.9g %.9g\n", m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2]);
    sq_buf_puts(&b, "</DataArray></Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (e = 0; e < m->ne; e++) {
        if (!vtk_type(m->etype[e])) continue;
        for (k = m->eptr[e]; k < m->eptr[e + 1]; k++) sq_buf_printf(&b, "%lld ", (long long)m->conn[k]);
        sq_buf_puts(&b, "\n");
    }
    sq_buf_puts(&b, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (e = 0; e < m->ne; e++) {
        if (!vtk_type(m->etype[e])) continue;
        off += m->eptr[e + 1] - m->eptr[e];
        sq_buf_printf(&b, "%lld\n", (long long)off);
    }
    sq_buf_puts(&b, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (e = 0; e < m->ne; e++)
        if (vtk_type(m->etype[e])) sq_buf_printf(&b, "%d\n", vtk_type(m->etype[e]));
    sq_buf_puts(&b, "</DataArray></Cells>\n<PointData>\n");
    for (f = 0; f < nfields; f++) {
        if (fields[f].scalar) { /* one component: a quantity to colour by */
            sq_buf_printf(&b, "<DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"1\" format=\"ascii\">\n",
                          fields[f].name);
            for (i = 0; i < m->nn; i++) sq_buf_printf(&b, "%.17g\n", fields[f].scalar[i]);
            sq_buf_puts(&b, "</DataArray>\n");
            continue;
        }
        sq_buf_printf(&b, "<DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"3\" format=\"ascii\">\n", fields[f].name);
        for (i = 0; i < m->nn; i++)
            sq_buf_printf(&b, "%.9g %.9g %.9g\n", fields[f].u_full[6 * i], fields[f].u_full[6 * i + 1],
                          fields[f].u_full[6 * i + 2]);
        sq_buf_puts(&b, "</DataArray>\n");
    }
    sq_buf_puts(&b, "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    rc = sq_file_write_atomic(path, b.failed ? NULL : b.data, b.len, err);
    sq_buf_free(&b);
    return rc;
}
