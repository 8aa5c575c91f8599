#include "render/offscreen_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkWindowToImageFilter.h>

#include "render/glx_shim.hpp"

namespace undex::render {

namespace {

// vtkGenericOpenGLRenderWindow asks its owner to make the context current through this event
// (e.g. before releasing graphics resources); the context is the process's only one.
void onMakeCurrent(vtkObject* caller, unsigned long, void* client, void*) {
  auto* context = static_cast<OffscreenContext*>(client);
  auto* window = static_cast<vtkGenericOpenGLRenderWindow*>(caller);
  const int* size = window->GetSize();
  context->makeCurrent(size[0], size[1]);
}

}  // namespace

OffscreenContext& OffscreenContext::instance() {
  static OffscreenContext context;
  return context;
}

OffscreenContext::OffscreenContext() {
  if (!glxShimActive()) {
    throw std::runtime_error(
        "undex render: the GLX shim (render/glx_shim.cpp) is not active in this executable; "
        "link it through target undex_render (which adds the shim objects and link options)");
  }
  // VTK 9.1's OpenGL2 backend needs a 3.2 core profile; 24-bit depth for the renderer.
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            2,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    throw std::runtime_error("undex render: OSMesaCreateContextAttribs (core 3.2) failed");
  }
  makeCurrent(800, 800);
}

OffscreenContext::~OffscreenContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OffscreenContext::makeCurrent(int width_px, int height_px) {
  const bool grow = width_px > buffer_width_px_ || height_px > buffer_height_px_;
  if (grow) {
    buffer_width_px_ = std::max(width_px, buffer_width_px_);
    buffer_height_px_ = std::max(height_px, buffer_height_px_);
    buffer_.assign(static_cast<std::size_t>(buffer_width_px_) * buffer_height_px_ * 4, 0);
  } else if (OSMesaGetCurrentContext() == context_) {
    return;
  }
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, buffer_width_px_,
                         buffer_height_px_)) {
    throw std::runtime_error("undex render: OSMesaMakeCurrent failed");
  }
}

vtkSmartPointer<vtkGenericOpenGLRenderWindow> OffscreenContext::makeRenderWindow(int width_px,
                                                                                 int height_px) {
  if (width_px <= 0 || height_px <= 0) {
    throw std::invalid_argument("undex render: render window size must be positive");
  }
  makeCurrent(width_px, height_px);
  auto window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window->SetSize(width_px, height_px);
  window->SetOffScreenRendering(1);
  window->SetReadyForRendering(true);
  window->SetIsCurrent(true);          // we made it current; VTK must not try GLX
  window->SetFrameBlitModeToNoBlit();  // keep the image in VTK's FBO; read it from there
  window->SetMultiSamples(0);          // deterministic pixels for image hashes
  vtkNew<vtkCallbackCommand> make_current;
  make_current->SetCallback(&onMakeCurrent);
  make_current->SetClientData(this);
  window->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
  return window;
}

vtkSmartPointer<vtkImageData> OffscreenContext::capture(vtkGenericOpenGLRenderWindow* window) {
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

namespace {
std::string glString(unsigned int name) {
  const auto* text = reinterpret_cast<const char*>(glGetString(name));
  return text != nullptr ? std::string(text) : std::string("(unknown)");
}
}  // namespace

std::string OffscreenContext::rendererString() {
  makeCurrent(1, 1);
  return glString(GL_RENDERER);
}

std::string OffscreenContext::versionString() {
  makeCurrent(1, 1);
  return glString(GL_VERSION);
}

}  // namespace undex::render
