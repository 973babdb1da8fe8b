/* Mesa 22.3.6 (Debian 12), llvmpipe: a draw in GL_FEEDBACK mode whose vertices come from a
   buffer object leaks that buffer's storage. Nothing frees it: not glDeleteBuffers, not
   destroying the context. Found through lightlab's ASan suite (GlEgl.LevelsEqualOSMesa, EGL:
   4 objects, 101,808 bytes in swrast_dri.so); the same happens in libOSMesa, where
   tests/lsan.supp hides it.

     gcc -g -fsanitize=address mesa-feedback-buffer-leak.c -o leak -lOSMesa
     for a in "0 0" "0 1" "1 0" "1 1"; do ./leak $a 2>&1 | grep SUMMARY; done

   argv[1]: 1 = draw in feedback mode (else GL_RENDER); argv[2]: 1 = vertices from a buffer
   object (else client memory). Measured (2026-12-13, GALLIUM_DRIVER=llvmpipe):
     0 0, 0 1, 1 0: 480 bytes in 5 allocations (what a bare OSMesa context always leaves)
     1 1:        13,024 bytes in 7 allocations: + one 496-byte object and the 12,000-byte
                 store (with its alignment), i.e. the buffer.
   lightlab's feedback level therefore draws from client arrays (lib/gl/levels.cpp). */
#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>
int main(int argc, char** argv) {
  int feedback = argc > 1 && argv[1][0] == '1';
  int buffer = argc > 2 && argv[2][0] == '1';
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, NULL);
  float* pixels = malloc(16 * 16 * 4 * sizeof(float));
  OSMesaMakeCurrent(ctx, pixels, GL_FLOAT, 16, 16);
  static float data[3 * 1000]; /* 12,000 bytes: easy to spot in a leak report */
  GLuint b = 0;
  glEnableClientState(GL_VERTEX_ARRAY);
  if (buffer) {
    glGenBuffers(1, &b);
    glBindBuffer(GL_ARRAY_BUFFER, b);
    glBufferData(GL_ARRAY_BUFFER, sizeof data, data, GL_STATIC_DRAW);
    glVertexPointer(3, GL_FLOAT, 0, 0);
  } else {
    glVertexPointer(3, GL_FLOAT, 0, data);
  }
  GLfloat fb[64];
  if (feedback) {
    glFeedbackBuffer(64, GL_3D_COLOR, fb);
    glRenderMode(GL_FEEDBACK);
  }
  glDrawArrays(GL_POINTS, 0, 1);
  if (feedback) printf("feedback floats: %d\n", glRenderMode(GL_RENDER));
  glFinish();
  if (buffer) {
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDeleteBuffers(1, &b);
  }
  printf("GL error: 0x%x\n", glGetError());
  OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
  OSMesaDestroyContext(ctx);
  free(pixels);
  return 0;
}
