// Private: the OpenGL 3.3 core entry points the drawing code uses, loaded through the back-end's
// GetProcAddress. Nothing links libGL: OSMesa and EGL each hand out their own dispatch, so both
// back-ends can live in one process without symbol clashes.
#pragma once

#include <string>

#include <GL/gl.h>
#include <GL/glext.h>

namespace isim::render::gl {

// X(return type, name, parameter list)
#define ISIM_GL_FUNCTIONS(X)                                                                  \
  X(const GLubyte*, GetString, (GLenum))                                                      \
  X(GLenum, GetError, (void))                                                                 \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                                         \
  X(void, Scissor, (GLint, GLint, GLsizei, GLsizei))                                          \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                                   \
  X(void, ClearDepth, (GLdouble))                                                             \
  X(void, Clear, (GLbitfield))                                                                \
  X(void, Enable, (GLenum))                                                                   \
  X(void, Disable, (GLenum))                                                                  \
  X(void, DepthFunc, (GLenum))                                                                \
  X(void, DepthMask, (GLboolean))                                                             \
  X(void, PixelStorei, (GLenum, GLint))                                                       \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*))                \
  X(void, ReadBuffer, (GLenum))                                                               \
  X(void, Finish, (void))                                                                     \
  X(void, GenFramebuffers, (GLsizei, GLuint*))                                                \
  X(void, DeleteFramebuffers, (GLsizei, const GLuint*))                                       \
  X(void, BindFramebuffer, (GLenum, GLuint))                                                  \
  X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint))                          \
  X(GLenum, CheckFramebufferStatus, (GLenum))                                                 \
  X(void, GenRenderbuffers, (GLsizei, GLuint*))                                               \
  X(void, DeleteRenderbuffers, (GLsizei, const GLuint*))                                      \
  X(void, BindRenderbuffer, (GLenum, GLuint))                                                 \
  X(void, RenderbufferStorage, (GLenum, GLenum, GLsizei, GLsizei))                            \
  X(GLuint, CreateShader, (GLenum))                                                           \
  X(void, ShaderSource, (GLuint, GLsizei, const GLchar* const*, const GLint*))                \
  X(void, CompileShader, (GLuint))                                                            \
  X(void, GetShaderiv, (GLuint, GLenum, GLint*))                                              \
  X(void, GetShaderInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                             \
  X(void, DeleteShader, (GLuint))                                                             \
  X(GLuint, CreateProgram, (void))                                                            \
  X(void, AttachShader, (GLuint, GLuint))                                                     \
  X(void, BindAttribLocation, (GLuint, GLuint, const GLchar*))                                \
  X(void, LinkProgram, (GLuint))                                                              \
  X(void, GetProgramiv, (GLuint, GLenum, GLint*))                                             \
  X(void, GetProgramInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                            \
  X(void, UseProgram, (GLuint))                                                               \
  X(void, DeleteProgram, (GLuint))                                                            \
  X(GLint, GetUniformLocation, (GLuint, const GLchar*))                                       \
  X(void, Uniform1f, (GLint, GLfloat))                                                        \
  X(void, Uniform2f, (GLint, GLfloat, GLfloat))                                               \
  X(void, Uniform2fv, (GLint, GLsizei, const GLfloat*))                                       \
  X(void, Uniform3f, (GLint, GLfloat, GLfloat, GLfloat))                                      \
  X(void, Uniform4f, (GLint, GLfloat, GLfloat, GLfloat, GLfloat))                             \
  X(void, UniformMatrix3fv, (GLint, GLsizei, GLboolean, const GLfloat*))                      \
  X(void, UniformMatrix4fv, (GLint, GLsizei, GLboolean, const GLfloat*))                      \
  X(void, GenVertexArrays, (GLsizei, GLuint*))                                                \
  X(void, DeleteVertexArrays, (GLsizei, const GLuint*))                                       \
  X(void, BindVertexArray, (GLuint))                                                          \
  X(void, GenBuffers, (GLsizei, GLuint*))                                                     \
  X(void, DeleteBuffers, (GLsizei, const GLuint*))                                            \
  X(void, BindBuffer, (GLenum, GLuint))                                                       \
  X(void, BufferData, (GLenum, GLsizeiptr, const void*, GLenum))                              \
  X(void, VertexAttribPointer, (GLuint, GLint, GLenum, GLboolean, GLsizei, const void*))      \
  X(void, EnableVertexAttribArray, (GLuint))                                                  \
  X(void, DrawArrays, (GLenum, GLint, GLsizei))                                              \
  X(void, GetIntegerv, (GLenum, GLint*))                                                      \
  X(void, RenderbufferStorageMultisample, (GLenum, GLsizei, GLenum, GLsizei, GLsizei))        \
  X(void, FramebufferTexture2D, (GLenum, GLenum, GLenum, GLuint, GLint))                     \
  X(void, DrawBuffer, (GLenum))                                                               \
  X(void, PolygonOffset, (GLfloat, GLfloat))                                                  \
  X(void, BlitFramebuffer, (GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLbitfield, GLenum)) \
  X(void, GenTextures, (GLsizei, GLuint*))                                                    \
  X(void, DeleteTextures, (GLsizei, const GLuint*))                                           \
  X(void, BindTexture, (GLenum, GLuint))                                                      \
  X(void, ActiveTexture, (GLenum))                                                            \
  X(void, TexImage2D, (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void*)) \
  X(void, TexParameteri, (GLenum, GLenum, GLint))                                             \
  X(void, GenerateMipmap, (GLenum))                                                           \
  X(void, Uniform1i, (GLint, GLint))

struct Api {
#define ISIM_GL_DECLARE(ret, name, params) ret(APIENTRY* name) params = nullptr;
  ISIM_GL_FUNCTIONS(ISIM_GL_DECLARE)
#undef ISIM_GL_DECLARE
};

using ProcLoader = void* (*)(const char* name);

// Fills *api through `loader` (called with "glGetString" etc.); throws std::runtime_error
// naming `backend` and the first missing entry point.
void LoadApi(ProcLoader loader, const std::string& backend, Api* api);

}  // namespace isim::render::gl
