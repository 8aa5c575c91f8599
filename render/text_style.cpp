#include "render/text_style.hpp"

#include <filesystem>
#include <string>

#include <vtkTextProperty.h>

namespace undex::render {

namespace {

const std::string& systemFont() {
  static const std::string path = [] {
    for (const char* candidate :
         {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
          "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
      std::error_code ignored;
      if (std::filesystem::is_regular_file(candidate, ignored)) return std::string(candidate);
    }
    return std::string();
  }();
  return path;
}

}  // namespace

void applyFigureText(vtkTextProperty* p, int size_px) {
  p->SetColor(0.0, 0.0, 0.0);
  p->SetOpacity(1.0);
  if (!systemFont().empty()) {
    p->SetFontFamily(VTK_FONT_FILE);
    p->SetFontFile(systemFont().c_str());
  } else {
    p->SetFontFamilyToArial();
  }
  p->SetFontSize(size_px);
  p->BoldOff();
  p->ItalicOff();
  p->ShadowOff();
}

}  // namespace undex::render
