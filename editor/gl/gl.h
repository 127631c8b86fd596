// OpenGL 3.3 core entry points, loaded at run time from the context's own
// get-proc function (glfwGetProcAddress or OSMesaGetProcAddress), so the
// window and the headless renderer run the same code and nothing links
// libGL. Include this instead of any system GL header.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace mofa::gl {

// X-macro list of every function we call: (type name, gl name).
#define MOFA_GL_FUNCTIONS(X)                                            \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                           \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                             \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                 \
  X(PFNGLBINDBUFFERBASEPROC, glBindBufferBase)                         \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                       \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)                     \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                               \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                       \
  X(PFNGLBLENDEQUATIONPROC, glBlendEquation)                           \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)                   \
  X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer)                       \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                 \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                           \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)         \
  X(PFNGLCLEARPROC, glClear)                                           \
  X(PFNGLCLEARCOLORPROC, glClearColor)                                 \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                           \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                           \
  X(PFNGLCREATESHADERPROC, glCreateShader)                             \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                           \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)                 \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                           \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)               \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                             \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                         \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                 \
  X(PFNGLDEPTHFUNCPROC, glDepthFunc)                                   \
  X(PFNGLDEPTHMASKPROC, glDepthMask)                                   \
  X(PFNGLDISABLEPROC, glDisable)                                       \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                                 \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)                             \
  X(PFNGLDRAWARRAYSINSTANCEDPROC, glDrawArraysInstanced)               \
  X(PFNGLENABLEPROC, glEnable)                                         \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)       \
  X(PFNGLFINISHPROC, glFinish)                                         \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)       \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)             \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                 \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                       \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                     \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                               \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                       \
  X(PFNGLGETERRORPROC, glGetError)                                     \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                               \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                   \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                             \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                     \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                               \
  X(PFNGLGETSTRINGPROC, glGetString)                                   \
  X(PFNGLGETUNIFORMBLOCKINDEXPROC, glGetUniformBlockIndex)             \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                 \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                               \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                               \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                                 \
  X(PFNGLREADPIXELSPROC, glReadPixels)                                 \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, glRenderbufferStorageMultisample) \
  X(PFNGLSCISSORPROC, glScissor)                                       \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                             \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                 \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                           \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                   \
  X(PFNGLUNIFORM3FVPROC, glUniform3fv)                                 \
  X(PFNGLUNIFORM4FVPROC, glUniform4fv)                                 \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                     \
  X(PFNGLUNIFORMBLOCKBINDINGPROC, glUniformBlockBinding)               \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                 \
  X(PFNGLVERTEXATTRIBDIVISORPROC, glVertexAttribDivisor)               \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, glVertexAttribIPointer)             \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)               \
  X(PFNGLVIEWPORTPROC, glViewport)

#define MOFA_GL_DECLARE(type, name) extern type name;
MOFA_GL_FUNCTIONS(MOFA_GL_DECLARE)
#undef MOFA_GL_DECLARE

using GetProc = void* (*)(const char* name);

// Loads every entry point and checks the context is OpenGL >= 3.3. False
// with *error naming the first missing function or the version found.
bool load(GetProc get_proc, std::string* error);

}  // namespace mofa::gl

// Code calls gl* as usual; these resolve to the loaded pointers.
using namespace mofa::gl;  // NOLINT: the GL API is a global C API by design
