#include "HvrImageDraw.h"

#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

namespace
{
const char* const QuadVS = "//VTK::System::Dec\n"
                           "attribute vec4 vertexMC;\n"
                           "attribute vec2 tcoordMC;\n"
                           "varying vec2 tcoordVC;\n"
                           "void main()\n"
                           "{\n"
                           "  tcoordVC = tcoordMC;\n"
                           "  gl_Position = vertexMC;\n"
                           "}\n";
const char* const QuadFS = "//VTK::System::Dec\n"
                           "//VTK::Output::Dec\n"
                           "varying vec2 tcoordVC;\n"
                           "uniform sampler2D source;\n"
                           "void main()\n"
                           "{\n"
                           "  gl_FragData[0] = texture2D(source, tcoordVC);\n"
                           "}\n";
}

HvrImageDraw::HvrImageDraw() = default;
HvrImageDraw::~HvrImageDraw() = default;

bool HvrImageDraw::Draw(vtkRenderer* ren,
  int width,
  int height,
  const unsigned char* rgba,
  bool smooth)
{
  auto* win = ren ? vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow()) : nullptr;
  if (!win || width <= 0 || height <= 0 || !rgba)
  {
    return false;
  }
  vtkOpenGLState* state = win->GetState();
  this->Texture->SetContext(win);
  const int filter = smooth ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  this->Texture->SetMinificationFilter(filter);
  this->Texture->SetMagnificationFilter(filter);
  this->Texture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Texture->SetWrapT(vtkTextureObject::ClampToEdge);
  if (!this->Texture->Create2DFromRaw(static_cast<unsigned int>(width),
        static_cast<unsigned int>(height),
        4,
        VTK_UNSIGNED_CHAR,
        const_cast<unsigned char*>(rgba)))
  {
    return false;
  }
  vtkShaderProgram* program = win->GetShaderCache()->ReadyShaderProgram(QuadVS, QuadFS, "");
  if (!program)
  {
    return false;
  }
  if (program != this->Quad.Program)
  {
    this->Quad.Program = program;
    this->Quad.VAO->ShaderProgramChanged();
  }

  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  // The quad covers the viewport exactly; texture coordinates 0..1 put texel centres on
  // pixel centres.
  float verts[12] = { -1.f, -1.f, 0.f, 1.f, -1.f, 0.f, 1.f, 1.f, 0.f, -1.f, 1.f, 0.f };
  float tcoords[8] = { 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f };
  this->Texture->Activate();
  program->SetUniformi("source", this->Texture->GetTextureUnit());
  vtkOpenGLRenderUtilities::RenderQuad(verts, tcoords, program, this->Quad.VAO);
  this->Texture->Deactivate();
  return true;
}

bool HvrImageDraw::DrawFloats(vtkRenderer* ren,
  int width,
  int height,
  const std::vector<float>& rgba,
  bool smooth)
{
  const size_t n = 4 * static_cast<size_t>(width) * height;
  if (width <= 0 || height <= 0 || rgba.size() != n)
  {
    return false;
  }
  this->Bytes.resize(n);
  for (size_t i = 0; i < n; ++i)
  {
    const float v = rgba[i] * 255.f + 0.5f;
    this->Bytes[i] = static_cast<unsigned char>(v <= 0.f ? 0.f : (v >= 255.f ? 255.f : v));
  }
  return this->Draw(ren, width, height, this->Bytes.data(), smooth);
}

void HvrImageDraw::ReleaseGraphicsResources(vtkWindow* w)
{
  this->Texture->ReleaseGraphicsResources(w);
  this->Quad.ReleaseGraphicsResources(w);
}
