/* fz.h: shared by the libFuzzer harnesses (tests/fuzz/fuzz_*.c, `make fuzz`). Every reader of
 * squeal takes a path, so each input is written to one file per process and read from there. */
#ifndef FZ_H
#define FZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../core/sq.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[512], fz_path[1024];

/* At exit: the input file and its directory go (a crash keeps them, with the artifact). */
static inline void fz_cleanup(void)
{
    if (fz_path[0]) remove(fz_path);
    if (fz_dir[0]) rmdir(fz_dir);
}

/* The input as the file dir/name, dir a fresh directory of this process under $TMPDIR (or
 * /tmp); its path (static). A file that cannot be written stops the run: a harness that
 * silently tests nothing would report "no finding". */
static inline const char *fz_file(const uint8_t *data, size_t size, const char *name)
{
    char *dir = fz_dir, *path = fz_path;
    FILE *f;
    if (!dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(dir, sizeof fz_dir, "%s/squeal_fuzz.%ld", t && *t ? t : "/tmp", (long)getpid());
        if (sq_mkdir_p(dir, NULL) != SQ_OK) {
            fprintf(stderr, "fuzz: cannot make %s\n", dir);
            abort();
        }
        atexit(fz_cleanup);
    }
    snprintf(path, sizeof fz_path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) {
        fprintf(stderr, "fuzz: cannot write %s\n", path);
        abort();
    }
    return path;
}

/* A reader's contract on any input: SQ_OK, or an input, I/O, memory or numerical error recorded
 * in the error record (SQ_ERR_ARG would be a broken internal contract). */
static inline void fz_expect(int rc, const sq_error *e)
{
    if (rc != SQ_OK && rc != e->status) {
        fprintf(stderr, "fuzz: status %d returned, the error record says %d '%s'\n", rc, e->status, e->what);
        abort();
    }
    if (rc != SQ_OK && rc != SQ_ERR_INPUT && rc != SQ_ERR_IO && rc != SQ_ERR_NOMEM && rc != SQ_ERR_NUMERIC) {
        fprintf(stderr, "fuzz: a reader returned status %d (%s)\n", rc, e->what);
        abort();
    }
}

#endif
