/* framepng.h — fast PNG encoding of rendered frames (ISA-L igzip).
 *
 * Frames are opaque renders written hundreds per run, so their encoder is chosen for speed:
 * 8-bit RGB, every row Sub-filtered, one IDAT chunk compressed by Intel ISA-L's igzip
 * (Debian's libisal-dev) at level 1 into a zlib stream. libpng can only compress with zlib,
 * hence this small writer of its own (the format: PNG 1.2, ISO/IEC 15948, chunks IHDR, IDAT,
 * IEND with CRC-32); base/pngio.c stays the general reader and writer.
 *
 * Chosen by measurement (session 7; thread CPU time per 1280x720 frame, min of 7-9, real frames
 * of make run's rollover, side and on-board cameras, at load average 3-8; compression alone):
 *                            side frame              on-board frame
 *     libdeflate 1, None      4.9-6.1 ms  58-87 kB    7.2-10.1 ms 243-283 kB  (what this was)
 *     libdeflate 1, Sub       9.1-10.2     53-77       12.4-13.1   215-249
 *     igzip 0 (static codes), None 0.8-1.2 114-154     2.7-3.4     336-384
 *     igzip 0, Sub            0.9-1.3      87-116      2.6-3.4     282-319
 *     igzip 1, None           0.9-1.3      87-122      3.0-3.6     294-336
 *     igzip 1, Sub            0.9-1.8      68-94       3.0-3.9     240-275   (chosen)
 *     igzip 1, Up / Average   1.3-1.7      88-130      2.5-3.9     247-278
 *     igzip 2, Sub            1.0-1.3      68-94       3.2-3.9     240-274   (= level 1)
 *     igzip 3, Sub           14-16         65-91      17-20        235-268
 * The Sub filter (16 bytes per SSE2 subtraction, ~0.1 ms a frame) makes igzip's output 17-23 %
 * smaller in about the same time; with it, files are about as large as libdeflate's without a
 * filter (side frames +14 %, on-board frames -2 %; make run's 550 frames 92.1 -> 93.2 MB) for
 * a fifth to a half of the time. Level 0 saves 3-13 % of the time for 16-28 % more bytes;
 * level 3 is slower than libdeflate. Whole framepng_write (rows, filter, compression, CRCs, the file),
 * 12 real frames at load 3: 8.5 ms and 166 kB a frame with libdeflate 1, 3.9 ms and 168 kB now.
 *
 * Deterministic: the same frame gives byte-identical files. igzip picks its SIMD code (AVX2,
 * AVX-512, SSE) for the CPU at run time, so another machine may compress the same pixels to
 * other (equally valid) bytes.
 *
 * Files are written atomically (a temporary file in the same folder, then rename) without an
 * fsync: frames can be regenerated, and a per-frame fsync costs wall time on a busy disk.
 * An encoder owns its buffers (allocated once for the largest frame, nothing per frame) and is
 * used by one thread at a time.
 */
#ifndef CRASHBOX_FRAMEPNG_H
#define CRASHBOX_FRAMEPNG_H

#include <stddef.h>

#include "base/error.h"

typedef struct framepng framepng;

/* An encoder for frames up to max_w x max_h pixels (each in [1, 8192]). NULL with e set
 * (EXIT_BAD_INPUT for sizes out of range, EXIT_INTERNAL when memory runs out). */
framepng *framepng_create(int max_w, int max_h, error *e);
void framepng_free(framepng *p);

/* The same without framepng_write's row buffer: only framepng_write_rows may be used. */
framepng *framepng_create_rows(int max_w, int max_h, error *e);

/* Bytes of a w x h frame's PNG rows (h * (1 + 3 w)): filter byte 0, then R G B per pixel. */
size_t framepng_rows_size(int w, int h);
/* Converts the w x h RGBA image rgba (rows stride bytes apart, alpha dropped) into those rows
 * at dst (framepng_rows_size bytes). */
void framepng_rows(unsigned char *dst, const unsigned char *rgba, int w, int h, size_t stride);
/* Writes rows prepared by framepng_rows (w x h, unfiltered; read only: the encoder Sub-filters
 * them into its own buffer as it compresses) to path as an RGB PNG; returns as below. */
int framepng_write_rows(framepng *p, const char *path, const unsigned char *rows, int w, int h, error *e);

/* Writes the w x h RGBA image rgba (top row first, rows stride_bytes apart, 0 meaning 4*w;
 * alpha ignored) to path as an RGB PNG. Returns 1; 0 with e set: EXIT_BAD_INPUT for a size
 * beyond the encoder's, EXIT_IO when the file cannot be created, written or renamed (naming
 * the path and the system's reason; nothing is left behind). */
int framepng_write(framepng *p, const char *path, const unsigned char *rgba, int w, int h,
                   int stride_bytes, error *e);

/* Size in bytes of the last file written (0 before the first). */
long framepng_last_bytes(const framepng *p);

#endif
