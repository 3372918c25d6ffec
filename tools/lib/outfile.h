/* SPDX-License-Identifier: MIT */
/*
 * outfile.h - the one way the host tools write an output file
 * (docs/cli.md "Output files").
 *
 * A regular file (or a name not yet taken) is written as PATH.tmp, created
 * exclusively in PATH's folder without following a symbolic link, synced,
 * and renamed over PATH only when the whole output is there: a failed or
 * stopped run leaves the old file as it was. A stream (a log read while it
 * grows) is written in place instead. A device or a FIFO is written
 * directly, never replaced. A symbolic link is followed: the file it names
 * is written and the link stays; a link to nothing is refused. "-" is
 * stdout. Every failure prints one line "PROG: cannot write 'PATH': why"
 * on stderr and removes the temporary.
 */
#ifndef OUTFILE_H
#define OUTFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define OUTFILE_PATH_MAX 4096U

typedef enum {
    OUTFILE_REPLACE, /* PATH.tmp renamed over PATH by outfile_commit */
    OUTFILE_STREAM   /* written in place as it comes */
} outfile_mode_t;

typedef struct {
    FILE *file;                       /* write here */
    char path[OUTFILE_PATH_MAX];      /* the file written: PATH, or the file its symbolic link names */
    char tmp[OUTFILE_PATH_MAX + 8U];  /* PATH.tmp while it is written; empty when written in place */
    const char *prog;
    const char *name;                 /* PATH as given: what messages name */
    bool ok;                          /* opened, and nothing failed since */
} outfile_t;

/* Opens PATH for writing (see above). A PATH.tmp in the way that is a
 * regular file of this user, left by a stopped run, is removed first;
 * anything else there (a symbolic link, a folder) is refused. */
bool outfile_open(outfile_t *out, const char *prog, const char *path, outfile_mode_t mode);
/* Flushes, syncs and closes the file; false (message printed, temporary
 * removed) when that failed. A set of files is synced whole before the
 * first is renamed into place. */
bool outfile_sync(outfile_t *out);
/* outfile_sync, then renames the temporary into place; false (message
 * printed, temporary removed) when any step failed. */
bool outfile_commit(outfile_t *out);
/* Closes the file and removes the temporary: the target is left as it was. */
void outfile_discard(outfile_t *out);

/* Whether PATH can be written, checked before a long run: opened as above
 * and discarded again, so nothing is left behind. Failures print
 * "PROG: cannot write 'PATH': why (NOTE)". */
bool outfile_check(const char *prog, const char *path, const char *note);

/* Whether two paths name one file: the same text; the same device and inode
 * when both exist ("a.csv" and "./a.csv", a symbolic link, a hard link); the
 * same name in the same folder when neither exists yet. "-" (stdin or
 * stdout) is no file. */
bool outfile_same(const char *a, const char *b);
/* True, after printing "PROG: OUT_OPT 'OUT' is the INPUT_OPT file: an output
 * never replaces an input", when OUT names the file INPUT. */
bool outfile_is_input(const char *prog, const char *out_opt, const char *out, const char *input_opt,
                      const char *input);

/* mkdir -p: creates DIR and the folders above it that are missing, *made
 * of them; false after printing "PROG: OPT: cannot create 'DIR': why" (and
 * removing what it made). */
bool outfile_mkdirs(const char *prog, const char *opt, const char *dir, size_t *made);
/* Removes the innermost MADE folders of DIR again, while they are empty. */
void outfile_rmdirs(const char *dir, size_t made);

#endif /* OUTFILE_H */
