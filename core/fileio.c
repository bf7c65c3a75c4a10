/* fileio.c: atomic file writes (temporary name + rename) and directory creation. */
#define _POSIX_C_SOURCE 200809L
#include "sq.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int sq_path_join(char *out, size_t n, const char *dir, const char *name, sq_error *err)
{
    int w = (dir && dir[0]) ? snprintf(out, n, "%s/%s", dir, name) : snprintf(out, n, "%s", name);
    if (w < 0 || (size_t)w >= n)
        return sq_error_set(err, SQ_ERR_ARG, NULL, 0, 0, "path", name, NULL,
                            "path too long (limit %zu characters)", n - 1);
    return SQ_OK;
}

int sq_file_write_atomic(const char *path, const char *data, size_t n, sq_error *err)
{
    char tmp[4200];
    FILE *f;
    int w = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    if (w < 0 || (size_t)w >= sizeof tmp)
        return sq_error_set(err, SQ_ERR_ARG, path, 0, 0, NULL, NULL, NULL, "path too long");
    if (!data) return sq_error_set(err, SQ_ERR_NOMEM, path, 0, 0, NULL, NULL, NULL,
                                   "out of memory while composing the file");
    f = fopen(tmp, "wb");
    if (!f) return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL,
                                "cannot create: %s", strerror(errno));
    if (fwrite(data, 1, n, f) != n || fflush(f) != 0) {
        int e = errno;
        fclose(f);
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "write failed: %s",
                            strerror(e));
    }
    if (fclose(f) != 0) {
        int e = errno;
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "close failed: %s",
                            strerror(e));
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return sq_error_set(err, SQ_ERR_IO, path, 0, 0, NULL, NULL, NULL, "rename failed: %s",
                            strerror(e));
    }
    return SQ_OK;
}

int sq_mkdir_p(const char *dir, sq_error *err)
{
    char p[4096];
    size_t i, n = strlen(dir);
    struct stat st;
    if (n == 0 || n >= sizeof p)
        return sq_error_set(err, SQ_ERR_ARG, dir, 0, 0, NULL, NULL, NULL,
                            "output directory name is empty or too long");
    memcpy(p, dir, n + 1);
    for (i = 1; i <= n; i++) {
        if (p[i] == '/' || p[i] == '\0') {
            char c = p[i];
            p[i] = '\0';
            if (mkdir(p, 0777) != 0 && errno != EEXIST)
                return sq_error_set(err, SQ_ERR_IO, p, 0, 0, NULL, NULL, NULL,
                                    "cannot create directory: %s", strerror(errno));
            p[i] = c;
        }
    }
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return sq_error_set(err, SQ_ERR_IO, dir, 0, 0, NULL, NULL, NULL, "not a directory");
    return SQ_OK;
}

int sq_pathf(char *out, size_t n, sq_error *err, const char *fmt, ...)
{
    va_list ap;
    int k;
    va_start(ap, fmt);
    k = vsnprintf(out, n, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= n)
        return sq_error_set(err, SQ_ERR_INPUT, NULL, 0, 0, out, NULL, NULL, "path longer than %zu characters", n - 1);
    return SQ_OK;
}

int sq_path_beside(const char *file, const char *rel, char *out, size_t n, sq_error *err)
{
    const char *slash = strrchr(file, '/');
    if (rel[0] == '/' || !slash) return sq_pathf(out, n, err, "%s", rel);
    return sq_pathf(out, n, err, "%.*s/%s", (int)(slash - file), file, rel);
}
