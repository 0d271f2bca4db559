// OSMesa and the few OpenGL calls the renderer makes itself, loaded at run time (dlopen) the
// first time a renderer is made: no command maps OSMesa and LLVM (~67 M instructions and
// ~90 ms of CPU at start-up, issue #18) unless it renders. MuJoCo's mjr_ functions find the
// same library themselves (its loader opens libOSMesa.so, which is the one already loaded).
// Internal to the render area.
#pragma once

#include <GL/osmesa.h>

#include <string>

namespace trajsim::sim::gl {

/// The functions, resolved from the one library.
struct Api {
  OSMesaContext (*CreateContextExt)(GLenum, GLint, GLint, GLint, OSMesaContext);
  GLboolean (*MakeCurrent)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  void (*DestroyContext)(OSMesaContext);
  OSMesaContext (*GetCurrentContext)();
  void (*PushAttrib)(GLbitfield);
  void (*PopAttrib)();
  void (*MatrixMode)(GLenum);
  void (*PushMatrix)();
  void (*PopMatrix)();
  void (*LoadIdentity)();
  void (*Viewport)(GLint, GLint, GLsizei, GLsizei);
  void (*DepthRange)(GLclampd, GLclampd);
  void (*Enable)(GLenum);
  void (*Disable)(GLenum);
  void (*DepthFunc)(GLenum);
  void (*DepthMask)(GLboolean);
  void (*ShadeModel)(GLenum);
  void (*Begin)(GLenum);
  void (*End)();
  void (*Color3f)(GLfloat, GLfloat, GLfloat);
  void (*Vertex3f)(GLfloat, GLfloat, GLfloat);
};

/// The loaded functions, or nullptr with `error` saying which library or symbol is missing
/// (loaded once per process; thread-safe).
const Api* api(std::string& error);

/// Whether api() has been called in this process: from then on OSMesa's rasterizer threads
/// may exist, and a forked child could not render (threads do not survive fork).
bool requested();

}  // namespace trajsim::sim::gl
