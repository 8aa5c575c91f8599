// One text style for every figure: black, plain, sans-serif.
#pragma once

class vtkTextProperty;

namespace undex::render {

// Sets black, plain text of `size_px` points. Uses DejaVu Sans from the system when present
// (fontconfig's default on Debian) because VTK's embedded "Arial" draws square brackets like
// parentheses, which would make "Pressure [GPa]" read "Pressure (GPa)"; otherwise falls back to
// VTK's embedded font.
void applyFigureText(vtkTextProperty* property, int size_px);

}  // namespace undex::render
