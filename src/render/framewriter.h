/* framewriter.h — writes rendered frames to PNG files on background threads.
 *
 * The simulation thread renders a frame, hands it to framewriter_submit (converted into PNG
 * rows, RGB with a filter byte, in one of nbuf buffers allocated at creation: the one pass
 * over the pixels the simulation thread pays) and carries on; writer threads (one per online
 * processor, at most FRAMEWRITER_MAX_THREADS) take the frames in submission order, compress
 * them with framepng.h (ISA-L igzip, RGB files, atomic) and write them, several at once, so
 * PNG encoding runs on every core in parallel with the stepping and rendering. When every
 * buffer is waiting to be written, submit blocks until one is free, so memory stays bounded
 * and a slow disk slows the run down instead of growing a queue. One writer serves frames of
 * any size up to its own (several cameras share it). Nothing is allocated per frame.
 *
 * The first write error (disk full, unwritable folder) is kept; later frames are dropped and
 * submit returns 0 from then on, so the caller can stop early. framewriter_finish reports it.
 * One thread submits; fw must not be shared between submitting threads.
 */
#ifndef CRASHBOX_FRAMEWRITER_H
#define CRASHBOX_FRAMEWRITER_H

#include "base/error.h"

#define FRAMEWRITER_PATH_MAX 4096   /* bytes in a frame's path, NUL included */
#define FRAMEWRITER_MAX_THREADS 4   /* writer threads at most */

typedef struct framewriter framewriter;

/* Starts the writer threads for RGBA frames up to w x h (w, h in [1, 8192]) with nbuf frame
 * buffers (nbuf in [1, 64]; 2 per thread is plenty: the writers only have to keep up on
 * average). Allocates nbuf * h * (1 + 3 w) bytes and ~h * 3 w bytes per thread. Returns NULL with e set: EXIT_BAD_INPUT for bad sizes,
 * EXIT_INTERNAL if memory or the thread cannot be had. */
framewriter *framewriter_create(int w, int h, int nbuf, error *e);

/* Queues the frame rgba (w x h RGBA, top row first, rows stride_bytes apart: 0 means 4*w, and
 * anything else below 4*w is a programmer error, asserted) to
 * be written to path (the caller builds the name, e.g. "out/run/frame_00042.png"). The pixels
 * and the path are copied before it returns. Blocks while all buffers are busy. Returns 1;
 * 0 with e set if an earlier frame failed to write (e gets that error; this frame is not
 * queued) or path is longer than FRAMEWRITER_PATH_MAX - 1 bytes (EXIT_IO). */
int framewriter_submit(framewriter *fw, const char *path, const unsigned char *rgba,
                       int stride_bytes, error *e);
/* The same for a w x h frame (1 <= w, h and at most the writer's size: asserted). */
int framewriter_submit_size(framewriter *fw, const char *path, const unsigned char *rgba, int w,
                            int h, int stride_bytes, error *e);

/* Waits until every queued frame is written, stops the thread and frees fw (always, also on
 * failure; NULL is accepted and returns 1). Returns 1 if every frame was written; 0 with e set
 * to the first write error (EXIT_IO naming the file). */
int framewriter_finish(framewriter *fw, error *e);

/* What the writers did (framewriter_finish_stats). */
typedef struct framewriter_stats {
    long written;           /* frames written */
    double encode_cpu_s;    /* CPU time of the writer threads compressing and writing them, s */
} framewriter_stats;
/* framewriter_finish, also filling st (if not NULL; zeroed for fw NULL). */
int framewriter_finish_stats(framewriter *fw, framewriter_stats *st, error *e);


#endif
