/* fuzz_inp.c: libFuzzer harness of the Abaqus-style .inp reader (fe/inp*.c): the deck read, its
 * sets, sections, couplings and ties resolved, converted to SI. */
#include "fz.h"

#include "../../fe/fe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "deck.inp");
    fe_mesh *m = NULL;
    sq_error e;
    int rc;
    sq_error_clear(&e);
    rc = fe_mesh_read_inp(path, &m, &e);
    fz_expect(rc, &e);
    if (rc == SQ_OK) {
        fe_dofmap *map = NULL;
        sq_error_clear(&e);
        fz_expect(fe_dofmap_build(m, NULL, 0, &map, &e), &e);
        fe_dofmap_free(&map);
    }
    fe_mesh_free(&m);
    return 0;
}
