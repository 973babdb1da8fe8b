/* LD_PRELOAD fault injection and audit for OSMesa, for the CLI tests (cli_env_faults.sh,
 * cli_gl_errors.sh). LLFAULT is a comma-separated list:
 *   no-context       OSMesaCreateContext* return NULL (no GL context: exit 3 expected)
 *   no-current       OSMesaMakeCurrent of a context fails
 *   no-proc=NAME     OSMesaGetProcAddress(NAME) returns NULL (a missing entry point)
 *   gl=NAME          the CALL-th call of NAME reaches Mesa with a bad argument, so that Mesa
 *                    itself raises the GL error (glLightfv, glMaterialfv, glMaterialf,
 *                    glLightModelfv, glShadeModel, glEnable, glViewport, glClear,
 *                    glDrawElements; glFinish: a bad glEnable right after it)
 *   call=K           which call of NAME (default 1)
 *   audit            report on stderr ("llfault: ...") every GL error still pending when a
 *                    context is released or destroyed, and contexts never destroyed
 *   slow-rename      rename() of a lightlab temporary (a name holding ".tmp") waits 2 s
 *                    first: a run is caught, every time, with its output written but not yet
 *                    in place (cli_atomic.sh, cli_interrupt.sh). A PNG is encoded in memory
 *                    and written in one call: its temporary lives 4 ms at 4096², too short
 *                    for a shell's polling to catch.
 * GL types are declared here by hand: lightlab keeps GL headers inside lib/gl. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef unsigned int GLenum;
typedef unsigned int GLbitfield;
typedef int GLint;
typedef int GLsizei;
typedef float GLfloat;
typedef unsigned char GLboolean;
typedef void* OSMesaContext;
typedef void (*Proc)(void);

enum { kGlNoError = 0, kGlLight0 = 0x4000 };

static int initialized, faultNoContext, faultNoCurrent, audit, slowRename, faultCall = 1, calls;
static char procMissing[128], glFault[128];
static long created, destroyed;

static void init(void) {
  if (initialized) return;
  initialized = 1;
  const char* spec = getenv("LLFAULT");
  if (!spec) return;
  char buffer[512];
  snprintf(buffer, sizeof buffer, "%s", spec);
  for (char* item = strtok(buffer, ","); item; item = strtok(NULL, ",")) {
    if (strcmp(item, "no-context") == 0)
      faultNoContext = 1;
    else if (strcmp(item, "no-current") == 0)
      faultNoCurrent = 1;
    else if (strcmp(item, "audit") == 0)
      audit = 1;
    else if (strcmp(item, "slow-rename") == 0)
      slowRename = 1;
    else if (strncmp(item, "no-proc=", 8) == 0)
      snprintf(procMissing, sizeof procMissing, "%s", item + 8);
    else if (strncmp(item, "gl=", 3) == 0)
      snprintf(glFault, sizeof glFault, "%s", item + 3);
    else if (strncmp(item, "call=", 5) == 0)
      faultCall = atoi(item + 5);
    else if (strcmp(item, "none") == 0)
      continue;
    else
      fprintf(stderr, "llfault: unknown LLFAULT item '%s'\n", item);
  }
}

/* The next definition of NAME (Mesa's). dlsym returns an object pointer: copied, not cast, into a
 * function pointer (ISO C has no conversion between the two). */
static Proc next(const char* name) {
  void* symbol = dlsym(RTLD_NEXT, name);
  if (!symbol) {
    fprintf(stderr, "llfault: %s not found\n", name);
    abort();
  }
  Proc f;
  memcpy(&f, &symbol, sizeof f);
  return f;
}

static Proc realProc(const char* name) {
  static Proc (*real)(const char*);
  if (!real) real = (Proc(*)(const char*))next("OSMesaGetProcAddress");
  return real(name);
}

/* True on the call of NAME that gets the fault. */
static int faultHere(void) { return ++calls == faultCall; }

/* Pending GL errors of the current context, reported and cleared. */
static void auditPending(const char* when) {
  if (!audit) return;
  GLenum (*getError)(void) = (GLenum(*)(void))realProc("glGetError");
  for (int i = 0; i < 8 && getError; ++i) {
    const GLenum e = getError();
    if (e == kGlNoError) break;
    fprintf(stderr, "llfault: GL error 0x%04x left unread when %s\n", e, when);
  }
}

__attribute__((destructor)) static void finish(void) {
  if (audit && created != destroyed)
    fprintf(stderr, "llfault: %ld OSMesa contexts created, %ld destroyed\n", created, destroyed);
}

/* OSMesa */

static OSMesaContext countCreated(OSMesaContext c) {
  if (c) ++created;
  return c;
}

OSMesaContext OSMesaCreateContextAttribs(const int* attribs, OSMesaContext share) {
  init();
  if (faultNoContext) return NULL;
  static OSMesaContext (*real)(const int*, OSMesaContext);
  if (!real) real = (OSMesaContext(*)(const int*, OSMesaContext))next("OSMesaCreateContextAttribs");
  return countCreated(real(attribs, share));
}

OSMesaContext OSMesaCreateContextExt(GLenum format, GLint depth, GLint stencil, GLint accum,
                                     OSMesaContext share) {
  init();
  if (faultNoContext) return NULL;
  static OSMesaContext (*real)(GLenum, GLint, GLint, GLint, OSMesaContext);
  if (!real)
    real = (OSMesaContext(*)(GLenum, GLint, GLint, GLint, OSMesaContext))next(
        "OSMesaCreateContextExt");
  return countCreated(real(format, depth, stencil, accum, share));
}

OSMesaContext OSMesaCreateContext(GLenum format, OSMesaContext share) {
  init();
  if (faultNoContext) return NULL;
  static OSMesaContext (*real)(GLenum, OSMesaContext);
  if (!real) real = (OSMesaContext(*)(GLenum, OSMesaContext))next("OSMesaCreateContext");
  return countCreated(real(format, share));
}

static OSMesaContext current(void) {
  static OSMesaContext (*real)(void);
  if (!real) real = (OSMesaContext(*)(void))next("OSMesaGetCurrentContext");
  return real();
}

GLboolean OSMesaMakeCurrent(OSMesaContext c, void* buffer, GLenum type, GLsizei w, GLsizei h) {
  init();
  static GLboolean (*real)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  if (!real)
    real = (GLboolean(*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei))next("OSMesaMakeCurrent");
  if (c && faultNoCurrent) return 0;
  if (current() && current() != c) auditPending("the context was released");
  return real(c, buffer, type, w, h);
}

void OSMesaDestroyContext(OSMesaContext c) {
  init();
  static void (*real)(OSMesaContext);
  if (!real) real = (void (*)(OSMesaContext))next("OSMesaDestroyContext");
  if (c && current() == c) auditPending("the context was destroyed");
  if (c) ++destroyed;
  real(c);
}

/* GL entry points with a fault: each calls Mesa's own with one bad argument. */

#define REAL(type, name) ((type)realProc(name))

static void wLightfv(GLenum light, GLenum pname, const GLfloat* v) {
  typedef void (*F)(GLenum, GLenum, const GLfloat*);
  REAL(F, "glLightfv")(faultHere() ? kGlLight0 + 100 : light, pname, v); /* GL_INVALID_ENUM */
}
static void wMaterialfv(GLenum face, GLenum pname, const GLfloat* v) {
  typedef void (*F)(GLenum, GLenum, const GLfloat*);
  REAL(F, "glMaterialfv")(face, faultHere() ? 0 : pname, v); /* GL_INVALID_ENUM */
}
static void wMaterialf(GLenum face, GLenum pname, GLfloat v) {
  typedef void (*F)(GLenum, GLenum, GLfloat);
  REAL(F, "glMaterialf")(face, pname, faultHere() ? 1000.0f : v); /* shininess: GL_INVALID_VALUE */
}
static void wLightModelfv(GLenum pname, const GLfloat* v) {
  typedef void (*F)(GLenum, const GLfloat*);
  REAL(F, "glLightModelfv")(faultHere() ? 0 : pname, v); /* GL_INVALID_ENUM */
}
static void wShadeModel(GLenum mode) {
  typedef void (*F)(GLenum);
  REAL(F, "glShadeModel")(faultHere() ? 0 : mode); /* GL_INVALID_ENUM */
}
static void wEnable(GLenum cap) {
  typedef void (*F)(GLenum);
  REAL(F, "glEnable")(faultHere() ? 0 : cap); /* GL_INVALID_ENUM */
}
static void wViewport(GLint x, GLint y, GLsizei w, GLsizei h) {
  typedef void (*F)(GLint, GLint, GLsizei, GLsizei);
  REAL(F, "glViewport")(x, y, faultHere() ? -1 : w, h); /* GL_INVALID_VALUE */
}
static void wClear(GLbitfield mask) {
  typedef void (*F)(GLbitfield);
  REAL(F, "glClear")(faultHere() ? 0xffffffffu : mask); /* GL_INVALID_VALUE */
}
static void wDrawElements(GLenum mode, GLsizei count, GLenum type, const void* indices) {
  typedef void (*F)(GLenum, GLsizei, GLenum, const void*);
  REAL(F, "glDrawElements")(mode, faultHere() ? -1 : count, type, indices); /* GL_INVALID_VALUE */
}
static void wFinish(void) {
  typedef void (*F)(void);
  typedef void (*E)(GLenum);
  REAL(F, "glFinish")();
  if (faultHere()) REAL(E, "glEnable")(0); /* GL_INVALID_ENUM, pending after glFinish */
}

static const struct {
  const char* name;
  Proc wrapper;
} kWrappers[] = {
    {"glLightfv", (Proc)wLightfv},           {"glMaterialfv", (Proc)wMaterialfv},
    {"glMaterialf", (Proc)wMaterialf},       {"glLightModelfv", (Proc)wLightModelfv},
    {"glShadeModel", (Proc)wShadeModel},     {"glEnable", (Proc)wEnable},
    {"glViewport", (Proc)wViewport},         {"glClear", (Proc)wClear},
    {"glDrawElements", (Proc)wDrawElements}, {"glFinish", (Proc)wFinish},
};

Proc OSMesaGetProcAddress(const char* name) {
  init();
  if (procMissing[0] && strcmp(name, procMissing) == 0) return NULL;
  if (glFault[0] && strcmp(name, glFault) == 0) {
    for (size_t i = 0; i < sizeof kWrappers / sizeof kWrappers[0]; ++i)
      if (strcmp(kWrappers[i].name, name) == 0) return kWrappers[i].wrapper;
    fprintf(stderr, "llfault: no fault for %s\n", name);
    abort();
  }
  return realProc(name);
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*);
  init();
  if (!real) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  if (slowRename && strstr(from, ".tmp")) {
    struct timespec wait = {2, 0};
    nanosleep(&wait, NULL); /* a signal ends the wait early: the process is ending anyway */
  }
  return real(from, to);
}
