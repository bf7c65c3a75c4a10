/* fuzz_condensed.c: libFuzzer harness of the squeal.condensed/1 reader (bridge/condensed.c) with
 * its stiffness checks (symmetry, semi-definiteness, the rigid-body null space). */
#include "fz.h"

#include "../../bridge/condensed.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "part.condensed");
    br_condensed c;
    sq_error e;
    int rc;
    if (size > 65536) return 0; /* nodes 1000 asks for a 6000^2 matrix: 288 MB and a dsyev of hours */
    sq_error_clear(&e);
    rc = br_condensed_read(path, &c, &e);
    fz_expect(rc, &e);
    if (rc == SQ_OK) br_condensed_free(&c);
    return 0;
}
