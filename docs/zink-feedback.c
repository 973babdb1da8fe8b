/* GL_FEEDBACK (GL_3D_COLOR) of one lit point on EGL surfaceless (docs/zink.md, "No vertex level on zink").
   cc docs/zink-feedback.c -o fb -lEGL -lOpenGL
   LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=zink VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json ./fb
   llvmpipe: "feedback: 8 values, colour 0.84 0.84 0.84 1"; zink (Mesa 22.3.6): SIGSEGV. */
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
int main(void) {
  PFNEGLGETPLATFORMDISPLAYEXTPROC gpd = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  EGLDisplay d = gpd(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  if (!eglInitialize(d, NULL, NULL)) return 3;
  eglBindAPI(EGL_OPENGL_API);
  EGLint attr[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  EGLContext c = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attr);
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) return 3;
  printf("%s\n", (const char*)glGetString(GL_RENDERER)); fflush(stdout);
  GLuint fb, rb; glGenFramebuffers(1, &fb); glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glGenRenderbuffers(1, &rb); glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 4, 4);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glViewport(0, 0, 4, 4);
  GLfloat buf[64];
  glEnable(GL_LIGHTING); glEnable(GL_LIGHT0);
  glFeedbackBuffer(64, GL_3D_COLOR, buf);
  glRenderMode(GL_FEEDBACK);
  glBegin(GL_POINTS); glNormal3f(0, 0, 1); glVertex3f(0, 0, 0); glEnd();
  GLint n = glRenderMode(GL_RENDER);
  printf("feedback: %d values, colour %g %g %g %g\n", n, buf[4], buf[5], buf[6], buf[7]);
  return 0;
}
