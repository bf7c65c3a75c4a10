/* fuzz_bridge.c: libFuzzer harness of the squeal.bridge/1 reader (bridge/exchange.c), and of the
 * knuckle frame it leads to: what the reader accepts must not break what comes after it. */
#include "fz.h"

#include "../../bridge/br.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "cases.bridge");
    br_case *cs = NULL;
    sq_error e;
    int n = 0, rc, i;
    sq_error_clear(&e);
    rc = br_read(path, &cs, &n, &e);
    fz_expect(rc, &e);
    for (i = 0; rc == SQ_OK && i < n; i++) {
        sq_error_clear(&e);
        fz_expect(br_knuckle_frame(&cs[i], &e), &e);
    }
    sq_free(cs);
    return 0;
}
