// The GLX shim that lets Debian's X-only VTK 9.1 render through OSMesa (see glx_shim.cpp).
#pragma once

namespace undex::render {

// True when this process's glXGetProcAddressARB and glXQueryVersion are the shim's, i.e. the
// executable links the shim objects and exports them ahead of libGLX. OffscreenContext checks it
// before creating a context, so a wrongly linked program fails with a clear message instead of
// crashing inside libX11.
bool glxShimActive();

}  // namespace undex::render
