/* fuzz_set.c: libFuzzer harness of the --set parser (core/override.c): each line of the input is
 * one assignment, applied to the repository's own configs (the first byte chooses the vehicle
 * config or the drum-shoe one), then the schema fill and the cross-key checks. */
#include "fz.h"

#include "../../lumped/lm.h"
#include "../../mbd/mbd.h"

#define FZ_MAX_SETS 16

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char buf[1 << 16];
    const char *sets[FZ_MAX_SETS];
    int nsets = 0, rc, which;
    size_t i, start = 1;
    sq_error e;
    if (size < 1 || size >= sizeof buf) return 0;
    which = data[0] & 1;
    memcpy(buf, data, size);
    buf[size] = '\0';
    for (i = 1; i <= size && nsets < FZ_MAX_SETS; i++)
        if (i == size || buf[i] == '\n' || buf[i] == '\0') {
            buf[i] = '\0';
            if (i > start) sets[nsets++] = buf + start;
            start = i + 1;
        }
    sq_error_clear(&e);
    if (which == 0) {
        mbd_config c;
        rc = mbd_config_load("vehicle_configs/compact_ehps.yaml", sets, nsets, &c, &e);
        if (rc == SQ_OK) mbd_config_free(&c);
    } else {
        lm_config c;
        rc = lm_config_load("vehicle_configs/drum_shoe_2dof.yaml", sets, nsets, &c, &e); /* no allocation */
    }
    if (rc == SQ_ERR_IO) {
        fprintf(stderr, "fuzz_set: run it from the checkout (%s)\n", e.what);
        abort();
    }
    fz_expect(rc, &e);
    return 0;
}
