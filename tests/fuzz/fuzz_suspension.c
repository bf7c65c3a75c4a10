/* fuzz_suspension.c: libFuzzer harness of the squeal.suspension/2 reader (and /1) (bridge/suspension.c)
 * with its stiffness checks (symmetry, semi-definiteness). */
#include "fz.h"

#include "../../bridge/br.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "axle.suspension");
    br_suspension *cs = NULL;
    sq_error e;
    int rc, n;
    sq_error_clear(&e);
    rc = br_suspension_read(path, &cs, &n, &e);
    fz_expect(rc, &e);
    br_suspension_free(&cs);
    return 0;
}
