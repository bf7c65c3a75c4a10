/* test_docs.c: every key of every config schema is documented in vehicle_configs/README.md. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "helpers.h"
#include "lumped/lm.h"
#include "mbd/mbd.h"
#include "fe/fe_study.h"

static void check_schema(const sq_schema *s, const char *doc, const char *prefix)
{
    size_t i;
    for (i = 0; i < s->n; i++) {
        char key[400];
        snprintf(key, sizeof key, "`%s%s`", prefix, s->keys[i].path);
        cr_expect(strstr(doc, key) != NULL, "vehicle_configs/README.md does not list %s (%s schema)",
                  key, s->name);
        if (s->keys[i].type == SQ_T_LIST) {
            char pre[400];
            snprintf(pre, sizeof pre, "%s%s[].", prefix, s->keys[i].path);
            check_schema(s->keys[i].sub, doc, pre);
        }
    }
}

Test(docs, every_config_key_is_in_the_key_reference)
{
    char *doc = th_read("vehicle_configs/README.md");
    cr_assert_not_null(doc);
    check_schema(&lm_drum_schema, doc, "");
    check_schema(&lm_belt_schema, doc, "");
    check_schema(&mbd_vehicle_schema, doc, "");
    check_schema(&fe_study_schema, doc, "");
    check_schema(&fe_cea_schema, doc, "");
    free(doc);
}
