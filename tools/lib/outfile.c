/* SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700 /* open flags, fsync, lstat, realpath */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sys/stat.h>

/* What is at a path once a symbolic link is followed. */
typedef enum { TARGET_NONE, TARGET_REGULAR, TARGET_DIRECT } target_t;

static void say(const outfile_t *out, const char *why, const char *note)
{
    fprintf(stderr, "%s: cannot write '%s': %s%s%s%s\n", out->prog, out->name, why, (note != NULL) ? " (" : "",
            (note != NULL) ? note : "", (note != NULL) ? ")" : "");
}

static void say_errno(const outfile_t *out, int err, const char *note)
{
    say(out, (err != 0) ? strerror(err) : "a write failed", note);
}

/* Fills out->path with the file that is written (a link followed) and says
 * what is there; false after a message. */
static bool resolve(outfile_t *out, const char *path, const char *note, target_t *target)
{
    if (strlen(path) >= OUTFILE_PATH_MAX) {
        say_errno(out, ENAMETOOLONG, note);
        return false;
    }
    strcpy(out->path, path);
    struct stat st;
    if (lstat(path, &st) != 0) {
        *target = TARGET_NONE;
        return true;
    }
    if (S_ISLNK(st.st_mode)) {
        char *real = realpath(path, NULL);
        if (real == NULL || strlen(real) >= OUTFILE_PATH_MAX || stat(real, &st) != 0) {
            say(out, "a symbolic link to no file (a link is followed, never replaced)", note);
            free(real);
            return false;
        }
        strcpy(out->path, real);
        free(real);
    }
    if (S_ISDIR(st.st_mode)) {
        say_errno(out, EISDIR, note);
        return false;
    }
    *target = S_ISREG(st.st_mode) ? TARGET_REGULAR : TARGET_DIRECT;
    return true;
}

/* PATH.tmp, created exclusively and never through a link; a regular file of
 * this user already there is a stopped run's and is replaced. */
static int create_tmp(const char *tmp)
{
    const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_NOCTTY;
    int fd = open(tmp, flags, 0666);
    struct stat st;
    if (fd < 0 && errno == EEXIST && lstat(tmp, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid() &&
        unlink(tmp) == 0) {
        fd = open(tmp, flags, 0666);
    }
    return fd;
}

/* Opens out->path (resolved) for writing; -1 after a message. */
static int open_target(outfile_t *out, target_t target, outfile_mode_t mode, const char *note)
{
    int fd = -1;
    if (target == TARGET_DIRECT) {
        fd = open(out->path, O_WRONLY | O_NOCTTY);
    } else if (mode == OUTFILE_STREAM) {
        fd = open(out->path, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_NOCTTY, 0666);
    } else {
        snprintf(out->tmp, sizeof out->tmp, "%s.tmp", out->path);
        fd = create_tmp(out->tmp);
        if (fd < 0 && errno == EEXIST) {
            char why[OUTFILE_PATH_MAX + 96U];
            snprintf(why, sizeof why, "'%s' is in the way and is no file a stopped run left: remove it", out->tmp);
            say(out, why, note);
            out->tmp[0] = '\0';
            return -1;
        }
        struct stat st;
        if (fd >= 0 && target == TARGET_REGULAR && stat(out->path, &st) == 0) {
            (void)fchmod(fd, st.st_mode & 07777); /* the replacement keeps the file's permissions */
        }
    }
    if (fd < 0) {
        say_errno(out, errno, note);
        out->tmp[0] = '\0';
    }
    return fd;
}

bool outfile_open(outfile_t *out, const char *prog, const char *path, outfile_mode_t mode)
{
    *out = (outfile_t){NULL, "", "", prog, path, false};
    if (strcmp(path, "-") == 0) {
        out->file = stdout;
        out->ok = true;
        return true;
    }
    target_t target = TARGET_NONE;
    if (!resolve(out, path, NULL, &target)) {
        return false;
    }
    const int fd = open_target(out, target, mode, NULL);
    if (fd < 0) {
        return false;
    }
    out->file = fdopen(fd, "w");
    if (out->file == NULL) {
        say_errno(out, errno, NULL);
        (void)close(fd);
        outfile_discard(out);
        return false;
    }
    out->ok = true;
    return true;
}

/* The rename reaches the disk with the folder's entry. */
static void sync_folder(const char *path)
{
    char dir[OUTFILE_PATH_MAX];
    const char *slash = strrchr(path, '/');
    snprintf(dir, sizeof dir, "%.*s", (slash == NULL) ? 1 : (slash == path) ? 1 : (int)(slash - path),
             (slash == NULL) ? "." : path);
    const int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        (void)close(fd);
    }
}

bool outfile_sync(outfile_t *out)
{
    FILE *f = out->file;
    if (f == NULL) {
        return out->ok;
    }
    out->file = NULL;
    if (f == stdout) {
        out->ok = !ferror(f); /* flushed, and a failure reported once, by cli_close_stdout */
        return out->ok;
    }
    errno = 0;
    bool ok = (fflush(f) == 0) && !ferror(f);
    int err = errno;
    struct stat st;
    if (ok && fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && fsync(fileno(f)) != 0) {
        ok = false;
        err = errno;
    }
    if (fclose(f) != 0 && ok) {
        ok = false;
        err = errno;
    }
    if (!ok) {
        say_errno(out, err, NULL);
        outfile_discard(out);
    }
    out->ok = ok;
    return ok;
}

bool outfile_commit(outfile_t *out)
{
    if (!outfile_sync(out)) {
        return false;
    }
    if (out->tmp[0] != '\0') {
        if (rename(out->tmp, out->path) != 0) {
            say_errno(out, errno, NULL);
            outfile_discard(out);
            return false;
        }
        out->tmp[0] = '\0';
        sync_folder(out->path);
    }
    return true;
}

void outfile_discard(outfile_t *out)
{
    if (out->file != NULL && out->file != stdout) {
        (void)fclose(out->file);
    }
    out->file = NULL;
    if (out->tmp[0] != '\0') {
        (void)unlink(out->tmp);
        out->tmp[0] = '\0';
    }
    out->ok = false;
}

bool outfile_check(const char *prog, const char *path, const char *note)
{
    outfile_t out = {NULL, "", "", prog, path, false};
    target_t target = TARGET_NONE;
    if (!resolve(&out, path, note, &target)) {
        return false;
    }
    if (target == TARGET_DIRECT) { /* opening a FIFO would wait for its reader */
        if (access(out.path, W_OK) != 0) {
            say_errno(&out, errno, note);
            return false;
        }
        return true;
    }
    const int fd = open_target(&out, target, OUTFILE_REPLACE, note);
    if (fd < 0) {
        return false;
    }
    (void)close(fd);
    outfile_discard(&out);
    return true;
}

/* The folder part of path ("." when it has none) and its last name. */
static bool split_path(const char *path, char *dir, size_t dir_size, const char **name)
{
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        snprintf(dir, dir_size, ".");
        *name = path;
        return true;
    }
    const size_t len = (slash == path) ? 1U : (size_t)(slash - path);
    if (len >= dir_size) {
        return false;
    }
    memcpy(dir, path, len);
    dir[len] = '\0';
    *name = slash + 1;
    return true;
}

bool outfile_same(const char *a, const char *b)
{
    if (strcmp(a, b) == 0) {
        return true;
    }
    struct stat sa;
    struct stat sb;
    const bool a_there = (stat(a, &sa) == 0);
    const bool b_there = (stat(b, &sb) == 0);
    if (a_there || b_there) {
        return a_there && b_there && (sa.st_dev == sb.st_dev) && (sa.st_ino == sb.st_ino);
    }
    char dir_a[OUTFILE_PATH_MAX];
    char dir_b[OUTFILE_PATH_MAX];
    const char *name_a = NULL;
    const char *name_b = NULL;
    if (!split_path(a, dir_a, sizeof dir_a, &name_a) || !split_path(b, dir_b, sizeof dir_b, &name_b) ||
        (strcmp(name_a, name_b) != 0) || (stat(dir_a, &sa) != 0) || (stat(dir_b, &sb) != 0)) {
        return false;
    }
    return (sa.st_dev == sb.st_dev) && (sa.st_ino == sb.st_ino);
}

bool outfile_is_input(const char *prog, const char *out_opt, const char *out, const char *input_opt,
                      const char *input)
{
    if (out == NULL || input == NULL || strcmp(out, "-") == 0 || strcmp(input, "-") == 0 ||
        !outfile_same(out, input)) {
        return false;
    }
    fprintf(stderr, "%s: %s '%s' is the %s file: an output never replaces an input\n", prog, out_opt, out,
            input_opt);
    return true;
}

bool outfile_mkdirs(const char *prog, const char *opt, const char *dir, size_t *made)
{
    *made = 0;
    char path[OUTFILE_PATH_MAX];
    if (strlen(dir) >= sizeof path) {
        fprintf(stderr, "%s: %s: cannot create '%s': %s\n", prog, opt, dir, strerror(ENAMETOOLONG));
        return false;
    }
    strcpy(path, dir);
    if (path[0] == '\0') {
        fprintf(stderr, "%s: %s: cannot create '': %s\n", prog, opt, strerror(ENOENT));
        return false;
    }
    for (char *p = path + 1;; p++) {
        const char c = *p;
        if (c != '/' && c != '\0') {
            continue;
        }
        *p = '\0';
        struct stat st;
        const int err = (mkdir(path, 0777) == 0) ? 0 : errno;
        *made = (err == 0) ? (*made + 1U) : 0U; /* only the innermost folders can be new */
        if (err != 0 && !(err == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
            fprintf(stderr, "%s: %s: cannot create '%s': %s\n", prog, opt, path,
                    strerror((err == EEXIST) ? ENOTDIR : err));
            *p = c;
            outfile_rmdirs(dir, *made);
            *made = 0;
            return false;
        }
        *p = c;
        if (c == '\0') {
            return true;
        }
    }
}

void outfile_rmdirs(const char *dir, size_t made)
{
    if (made == 0U) {
        return;
    }
    char path[OUTFILE_PATH_MAX];
    snprintf(path, sizeof path, "%s", dir);
    for (size_t k = 0; k < made; k++) {
        size_t len = strlen(path);
        while (len > 1U && path[len - 1U] == '/') {
            path[--len] = '\0';
        }
        if (rmdir(path) != 0) {
            return;
        }
        char *slash = strrchr(path, '/');
        if (slash == NULL) {
            return;
        }
        *slash = '\0';
    }
}
