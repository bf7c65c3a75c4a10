/* fuzz_config.c: libFuzzer harness of the config loaders: the YAML tree (core/yaml_tree.c), the
 * schema fill and each command's cross-key checks: vehicle (mbd/vehicle_config.c) with its
 * pipeline keys, lumped model, FE study and corner CEA study (the last two read the mesh the
 * config names, relative to the config: none exists beside the input, so a mesh key ends there). */
#include "fz.h"

#include "../../fe/fe_study.h"
#include "../../lumped/lm.h"
#include "../../mbd/mbd.h"
#include "../../pipeline/pl.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_file(data, size, "config.yaml");
    sq_error e;
    int rc;
    {
        mbd_config c;
        sq_error_clear(&e);
        rc = mbd_config_load(path, NULL, 0, &c, &e);
        fz_expect(rc, &e);
        if (rc == SQ_OK) mbd_config_free(&c);
    }
    {
        pl_config c;
        sq_error_clear(&e);
        rc = pl_config_load(path, NULL, 0, &c, &e);
        fz_expect(rc, &e);
        if (rc == SQ_OK) pl_config_free(&c);
    }
    {
        lm_config c;
        sq_error_clear(&e);
        rc = lm_config_load(path, NULL, 0, &c, &e); /* holds no allocation */
        fz_expect(rc, &e);
    }
    {
        fe_study s;
        sq_error_clear(&e);
        rc = fe_study_load(path, NULL, 0, &s, &e);
        fz_expect(rc, &e);
        if (rc == SQ_OK) fe_study_free(&s);
    }
    {
        fe_cea_study s;
        sq_error_clear(&e);
        rc = fe_cea_study_load(path, NULL, 0, &s, &e);
        fz_expect(rc, &e);
        if (rc == SQ_OK) fe_cea_study_free(&s);
    }
    return 0;
}
