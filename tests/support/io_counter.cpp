// Interposes the C library's I/O entry points and counts calls while an IoScope is open. The
// executable's definitions win over libc's for the program and for the shared libraries it
// loads (libstdc++'s streams included); each forwards to the next definition (libc's).
// Test-only global state by necessity.

// When optimising, glibc's <stdio.h> defines putchar and vprintf as inline functions
// (__USE_EXTERN_INLINES); clang then rejects the definitions below as redefinitions. This file
// must define them itself, so it asks for the plain declarations.
#ifndef __NO_INLINE__
#define __NO_INLINE__ 1
#endif

#include "support/io_counter.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/types.h>
#include <sys/uio.h>

#include <atomic>
#include <cstdarg>
#include <cstdio>

#undef putc
#undef putchar

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_calls{0};
inline void note_io() {
  if (g_counting.load(std::memory_order_relaxed)) g_calls.fetch_add(1);
}
template <class F>
F next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

using WriteFn = ssize_t (*)(int, const void*, size_t);
using PwriteFn = ssize_t (*)(int, const void*, size_t, off_t);
using WritevFn = ssize_t (*)(int, const struct iovec*, int);
using ReadFn = ssize_t (*)(int, void*, size_t);
using OpenFn = int (*)(const char*, int, ...);
using OpenatFn = int (*)(int, const char*, int, ...);
using FopenFn = FILE* (*)(const char*, const char*);
using FwriteFn = size_t (*)(const void*, size_t, size_t, FILE*);
using FreadFn = size_t (*)(void*, size_t, size_t, FILE*);
using FputsFn = int (*)(const char*, FILE*);
using PutsFn = int (*)(const char*);
using FputcFn = int (*)(int, FILE*);
using PutcharFn = int (*)(int);
using VfprintfFn = int (*)(FILE*, const char*, va_list);
using VprintfFn = int (*)(const char*, va_list);

// Resolved once at start-up, before any test runs (dlsym may allocate).
struct Real {
  WriteFn write = next<WriteFn>("write");
  PwriteFn pwrite = next<PwriteFn>("pwrite");
  WritevFn writev = next<WritevFn>("writev");
  ReadFn read = next<ReadFn>("read");
  OpenFn open = next<OpenFn>("open");
  OpenatFn openat = next<OpenatFn>("openat");
  FopenFn fopen = next<FopenFn>("fopen");
  FwriteFn fwrite = next<FwriteFn>("fwrite");
  FreadFn fread = next<FreadFn>("fread");
  FputsFn fputs = next<FputsFn>("fputs");
  PutsFn puts = next<PutsFn>("puts");
  FputcFn fputc = next<FputcFn>("fputc");
  FputcFn putc = next<FputcFn>("putc");
  PutcharFn putchar = next<PutcharFn>("putchar");
  VfprintfFn vfprintf = next<VfprintfFn>("vfprintf");
  VprintfFn vprintf = next<VprintfFn>("vprintf");
};
const Real& real() {
  static const Real r;
  return r;
}
const Real& g_init = real();  // resolve at static initialisation
}  // namespace

extern "C" {
ssize_t write(int fd, const void* buf, size_t n) {
  note_io();
  return real().write(fd, buf, n);
}
ssize_t pwrite(int fd, const void* buf, size_t n, off_t offset) {
  note_io();
  return real().pwrite(fd, buf, n, offset);
}
ssize_t writev(int fd, const struct iovec* iov, int count) {
  note_io();
  return real().writev(fd, iov, count);
}
ssize_t read(int fd, void* buf, size_t n) {
  note_io();
  return real().read(fd, buf, n);
}
int open(const char* path, int flags, ...) {
  note_io();
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = (flags & O_CREAT) != 0 ? static_cast<mode_t>(va_arg(ap, int)) : 0;
  va_end(ap);
  return real().open(path, flags, mode);
}
int openat(int dir, const char* path, int flags, ...) {
  note_io();
  va_list ap;
  va_start(ap, flags);
  const mode_t mode = (flags & O_CREAT) != 0 ? static_cast<mode_t>(va_arg(ap, int)) : 0;
  va_end(ap);
  return real().openat(dir, path, flags, mode);
}
FILE* fopen(const char* path, const char* mode) {
  note_io();
  return real().fopen(path, mode);
}
size_t fwrite(const void* p, size_t size, size_t n, FILE* f) {
  note_io();
  return real().fwrite(p, size, n, f);
}
size_t fread(void* p, size_t size, size_t n, FILE* f) {
  note_io();
  return real().fread(p, size, n, f);
}
int fputs(const char* s, FILE* f) {
  note_io();
  return real().fputs(s, f);
}
int puts(const char* s) {
  note_io();
  return real().puts(s);
}
int fputc(int c, FILE* f) {
  note_io();
  return real().fputc(c, f);
}
int putc(int c, FILE* f) {
  note_io();
  return real().putc(c, f);
}
int putchar(int c) {
  note_io();
  return real().putchar(c);
}
int vfprintf(FILE* f, const char* format, va_list ap) {
  note_io();
  return real().vfprintf(f, format, ap);
}
int vprintf(const char* format, va_list ap) {
  note_io();
  return real().vprintf(format, ap);
}
int fprintf(FILE* f, const char* format, ...) {
  note_io();
  va_list ap;
  va_start(ap, format);
  const int r = real().vfprintf(f, format, ap);
  va_end(ap);
  return r;
}
int printf(const char* format, ...) {
  note_io();
  va_list ap;
  va_start(ap, format);
  const int r = real().vprintf(format, ap);
  va_end(ap);
  return r;
}
}

namespace mavmpc::test {

IoScope::IoScope() {
  (void)g_init;
  g_calls = 0;
  g_counting = true;
}
IoScope::~IoScope() { g_counting = false; }
long IoScope::count() {
  g_counting = false;
  return g_calls.load();
}

}  // namespace mavmpc::test
