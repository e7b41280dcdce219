/* Stand-alone replacement for libFuzzer's main: replays every file of the given corpus
 * folders and then -runs=N deterministic mutations of them (byte flips, insertions,
 * deletions, splices). Exit 0 when no input crashed (sanitizers abort otherwise).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct { uint8_t *data; size_t size; } input;

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t next(void) { rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17; return rng; }

static int load(const char *path, input *in) {
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n < 0 || n > (1 << 20)) { fclose(f); return -1; }
  in->data = malloc((size_t)n + 1);
  in->size = fread(in->data, 1, (size_t)n, f);
  fclose(f);
  return 0;
}

static const char *tokens[] = {"<", ">", "\"", "=", "/>", "</", "nan", "inf", "-1", "0", "1e308", ",", "\n",
                               "#", "<patch ", "<strip ", "<field ", "<material ", "&amp;", "<!DOCTYPE x [", "B_mT"};

static void mutate(const input *seed, input *out) {
  size_t cap = seed->size + 64;
  out->data = malloc(cap);
  memcpy(out->data, seed->data, seed->size);
  out->size = seed->size;
  int k = 1 + (int)(next() % 4);
  for (int j = 0; j < k; ++j) {
    size_t pos = out->size ? (size_t)(next() % out->size) : 0;
    switch (next() % 4) {
      case 0: if (out->size) out->data[pos] ^= (uint8_t)(1u << (next() % 8)); break;
      case 1: if (out->size > 1) { memmove(out->data + pos, out->data + pos + 1, out->size - pos - 1); out->size--; } break;
      case 2: if (out->size) out->data[pos] = (uint8_t)(next() % 256); break;
      default: {
        const char *t = tokens[next() % (sizeof tokens / sizeof *tokens)];
        size_t n = strlen(t);
        if (out->size + n <= cap) {
          memmove(out->data + pos + n, out->data + pos, out->size - pos);
          memcpy(out->data + pos, t, n);
          out->size += n;
        }
      }
    }
  }
}

int main(int argc, char **argv) {
  long runs = 1000;
  input *seeds = NULL;
  size_t n = 0;
  for (int a = 1; a < argc; ++a) {
    if (strncmp(argv[a], "-runs=", 6) == 0) { runs = atol(argv[a] + 6); continue; }
    DIR *d = opendir(argv[a]);
    if (!d) { seeds = realloc(seeds, (n + 1) * sizeof *seeds); if (load(argv[a], &seeds[n]) == 0) n++; continue; }
    struct dirent *e;
    while ((e = readdir(d))) {
      if (e->d_name[0] == '.') continue;
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
      seeds = realloc(seeds, (n + 1) * sizeof *seeds);
      if (load(path, &seeds[n]) == 0) n++;
    }
    closedir(d);
  }
  if (n == 0) { fprintf(stderr, "fuzz driver: no seed inputs\n"); return 1; }
  for (size_t i = 0; i < n; ++i) LLVMFuzzerTestOneInput(seeds[i].data, seeds[i].size);
  for (long r = 0; r < runs; ++r) {
    input m;
    mutate(&seeds[next() % n], &m);
    LLVMFuzzerTestOneInput(m.data, m.size);
    free(m.data);
  }
  printf("fuzz driver: %zu seeds, %ld mutations, no crash\n", n, runs);
  for (size_t i = 0; i < n; ++i) free(seeds[i].data);
  free(seeds);
  return 0;
}
