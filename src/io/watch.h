/*
 * watch.h -- notice when any of a set of files changes, for hot reload.
 *
 * Editors save by writing a temporary file and renaming it over the old
 * one, which replaces the inode: a watch on the file itself would go
 * silent after the first save.  So we watch the directories that hold the
 * files (inotify) and pick out the events whose name is one of ours.
 * Where inotify is unavailable (or CABLAB_WATCH=poll is set in the
 * environment, which the tests use) we fall back to comparing stat() of
 * every file at most every WATCH_POLL_MS milliseconds.
 *
 * Typical loop: poll(2) on watch_fd() (when it is >= 0) with a timeout no
 * longer than watch_timeout_ms(), then call watch_check().
 */
#ifndef CABLAB_WATCH_H
#define CABLAB_WATCH_H

/* Fast enough that a save is picked up well within half a second, slow
 * enough that stat() on a handful of files costs nothing. */
#define WATCH_POLL_MS 250

typedef struct Watch Watch;

/* A watcher with no files.  NULL only when out of memory. */
Watch *watch_new(void);
void watch_free(Watch *w);

/* Starts watching path (it need not exist yet: creating it counts as a
 * change).  Adding the same path twice is harmless.  Returns 0, or -1 when
 * out of memory. */
int watch_add(Watch *w, const char *path);

/* Forgets every file (the set a reload read is then added again). */
void watch_clear(Watch *w);

/* The descriptor that becomes readable on a change, or -1 when polling. */
int watch_fd(const Watch *w);

/* The longest the caller should wait before the next watch_check():
 * -1 (forever, the fd wakes it) with inotify, WATCH_POLL_MS when polling. */
int watch_timeout_ms(const Watch *w);

/* 1 if a watched file changed since the last call, else 0.  Never blocks. */
int watch_check(Watch *w);

/* 1 when the stat() fallback is in use (shown in the TUI's help). */
int watch_polling(const Watch *w);

#endif
