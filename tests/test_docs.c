/* test_docs.c: every key of every config schema is documented in vehicle_configs/README.md; the
 * layout's include rules (scripts/check-deps.sh) hold and catch a forbidden include. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "helpers.h"
#include "lumped/lm.h"
#include "mbd/mbd.h"
#include "fe/fe_study.h"
#include "pipeline/pl.h"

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
    check_schema(&pl_schema, doc, "");
    check_schema(&fe_study_schema, doc, "");
    check_schema(&fe_cea_schema, doc, "");
    free(doc);
}

/* The include rules: this tree passes; an FE file that includes the MBD's header (the stages
 * must meet in bridge/ only) fails, naming the file and line. */
Test(docs, the_include_rules_hold_and_a_stage_including_another_fails)
{
    char dir[1024], sub[1100], cmd[2400], log[1100];
    char *text;
    int st;
    th_tmpdir("check_deps", dir);
    st = system("sh scripts/check-deps.sh . >/dev/null 2>&1");
    cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 0, "this tree breaks an include rule: run make check-deps");
    snprintf(sub, sizeof sub, "%s/fe", dir);
    cr_assert_eq(mkdir(sub, 0755), 0);
    th_write(sub, "ok.c", "#include \"fe.h\"\n#include \"../bridge/condensed.h\"\n");
    th_write(sub, "bad.c", "#include \"fe.h\"\n\n#include \"../mbd/mbd.h\"\n");
    snprintf(log, sizeof log, "%s/log", dir);
    snprintf(cmd, sizeof cmd, "sh scripts/check-deps.sh '%s' >'%s' 2>&1", dir, log);
    st = system(cmd);
    cr_assert(WIFEXITED(st) && WEXITSTATUS(st) == 1, "a forbidden include passed");
    text = th_read(log);
    cr_assert_not_null(text);
    cr_expect(strstr(text, "fe/bad.c:3: includes mbd/mbd.h") != NULL, "%s", text);
    cr_expect(strstr(text, "ok.c") == NULL, "an allowed include was refused: %s", text);
    free(text);
}
