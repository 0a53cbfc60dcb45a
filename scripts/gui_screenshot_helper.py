"""Helper of scripts/gui_screenshot.sh (the README's screenshot of the ParaView GUI).

Two uses:
  * inside the ParaView desktop application, from the Python shell events of the XML test
    script that gui_screenshot.sh writes:
        import sys; sys.path.insert(0, DIR); import gui_screenshot_helper as h; h.setup()
    setup() fixes the picture (camera, background, colour map, opacity function);
    capture() converts the X server's framebuffer to the output PNG while the window is shown.
  * from the command line, to convert an XWD file (e.g. Xvfb's -fbdir framebuffer):
        pvpython gui_screenshot_helper.py XWD_FILE OUT.png [X Y W H]

Environment (GUI use): GUI_SCREENSHOT_XWD (Xvfb's DIR/Xvfb_screen0), GUI_SCREENSHOT_OUT (PNG);
capture_as(NAME, ...) (scripts/guide_screenshots.sh) writes GUI_SCREENSHOT_DIR/NAME instead.
"""
import os
import struct
import sys

# hybrid-render's inferno-like colour map, at fractions of the data range.
COLORS = [(0.0, 0.0, 0.0, 0.016), (0.25, 0.341, 0.063, 0.431), (0.5, 0.737, 0.216, 0.329),
          (0.75, 0.976, 0.557, 0.035), (1.0, 0.988, 1.0, 0.643)]


def read_xwd(path):
    """Returns (height, width, 3) uint8 RGB of a ZPixmap XWD file with 24/32 bits per pixel."""
    import numpy

    with open(path, "rb") as f:
        data = f.read()
    for endian in (">", "<"):
        fields = struct.unpack(endian + "25I", data[:100])
        if fields[1] == 7:  # file_version
            break
    else:
        raise ValueError("%s is not an XWD (version 7) file" % path)
    (header_size, _, pixmap_format, _, width, height, _, byte_order, _, _, _, bits_per_pixel,
     bytes_per_line, _, red_mask, green_mask, blue_mask, _, _, ncolors) = fields[:20]
    if pixmap_format != 2 or bits_per_pixel not in (24, 32):
        raise ValueError("unsupported XWD: format %d, %d bits per pixel" % (pixmap_format, bits_per_pixel))
    offset = header_size + 12 * ncolors  # header (with window name), then the colormap
    rows = numpy.frombuffer(data, numpy.uint8, height * bytes_per_line, offset)
    rows = rows.reshape(height, bytes_per_line)
    nbytes = bits_per_pixel // 8
    pixels = rows[:, : width * nbytes].reshape(height, width, nbytes).astype(numpy.uint32)
    if byte_order == 0:  # LSBFirst
        value = sum(pixels[:, :, i] << (8 * i) for i in range(nbytes))
    else:
        value = sum(pixels[:, :, i] << (8 * (nbytes - 1 - i)) for i in range(nbytes))

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((value & mask) >> shift).astype(numpy.uint8)

    return numpy.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def write_png(rgb, path):
    """Writes (height, width, 3) uint8 RGB, top row first, with VTK's PNG writer."""
    import numpy
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    height, width = rgb.shape[:2]
    image = vtkImageData()
    image.SetDimensions(width, height, 1)
    flat = numpy.ascontiguousarray(rgb[::-1]).reshape(-1, 3)  # VTK's first row is the bottom
    array = numpy_to_vtk(flat, deep=1)
    array.SetName("rgb")
    image.GetPointData().SetScalars(array)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.SetCompressionLevel(9)
    writer.Write()


def window_box(rgb):
    """Bounding box (x, y, w, h) of what is not the root window's black: the main window."""
    import numpy

    lit = rgb.max(axis=2) > 0
    ys, xs = numpy.nonzero(lit)
    if not len(xs):
        return 0, 0, rgb.shape[1], rgb.shape[0]
    return int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)


def convert(xwd, out, box=None):
    rgb = read_xwd(xwd)
    x, y, w, h = box or window_box(rgb)
    write_png(rgb[y:y + h, x:x + w], out)
    return x, y, w, h


# ---- Inside the ParaView GUI (Python shell events of the XML script). The shell only prints
# an exception, so capture() refuses (no OUT.done for gui_screenshot.sh) unless both steps ran.
_done = set()


def fill_screen():
    """Moves and resizes the ParaView main window to the whole screen with Xlib (ctypes).

    Xvfb has no window manager to maximize it; without one, the X server applies the
    request itself and Qt lays the window out again.
    """
    import ctypes

    x11 = ctypes.CDLL("libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x11.XDisplayWidth.argtypes = x11.XDisplayHeight.argtypes = [ctypes.c_void_p, ctypes.c_int]
    x11.XQueryTree.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_ulong),
                               ctypes.POINTER(ctypes.c_ulong),
                               ctypes.POINTER(ctypes.POINTER(ctypes.c_ulong)),
                               ctypes.POINTER(ctypes.c_uint)]
    x11.XFetchName.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_char_p)]
    x11.XMoveResizeWindow.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int,
                                      ctypes.c_uint, ctypes.c_uint]
    x11.XSync.argtypes = [ctypes.c_void_p, ctypes.c_int]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x11.XFree.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(None)
    if not display:
        raise RuntimeError("cannot open the X display")
    try:
        width, height = x11.XDisplayWidth(display, 0), x11.XDisplayHeight(display, 0)
        root, parent = ctypes.c_ulong(), ctypes.c_ulong()
        children, count = ctypes.POINTER(ctypes.c_ulong)(), ctypes.c_uint()
        x11.XQueryTree(display, x11.XDefaultRootWindow(display), ctypes.byref(root),
                       ctypes.byref(parent), ctypes.byref(children), ctypes.byref(count))
        resized = 0
        for i in range(count.value):
            name = ctypes.c_char_p()
            if x11.XFetchName(display, children[i], ctypes.byref(name)) and name.value:
                if name.value.startswith(b"ParaView"):
                    x11.XMoveResizeWindow(display, children[i], 0, 0, width, height)
                    resized += 1
                x11.XFree(name)
        if children:
            x11.XFree(children)
        x11.XSync(display, 0)
    finally:
        x11.XCloseDisplay(display)
    if not resized:
        raise RuntimeError("no ParaView window found")
    _done.add("fill_screen")


def setup():
    import paraview.simple as ps

    src = ps.GetActiveSource()
    view = ps.GetActiveView()
    display = ps.GetDisplayProperties(src, view)
    if display.Representation != "Hybrid Volume":
        raise RuntimeError("the representation is %r, not Hybrid Volume" % display.Representation)
    ps._DisableFirstRenderCameraReset()
    view.OrientationAxesVisibility = 1
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.32, 0.34, 0.43]
    # The unit cube's centre from direction (0.35, 0.45, 1), 30 degree view angle, at 0.9 of
    # the distance where the mesh's bounding sphere fills the view's height.
    view.CameraFocalPoint = [0.5, 0.5, 0.5]
    view.CameraPosition = [1.4157, 1.6773, 3.1162]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraViewAngle = 30.0
    lo, hi = src.PointData["density"].GetRange(0)
    lut = ps.GetColorTransferFunction("density")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RGBPoints = [v for f, r, g, b in COLORS for v in (lo + f * (hi - lo), r, g, b)]
    lut.ScalarRangeInitialized = 1
    pwf = ps.GetOpacityTransferFunction("density")
    pwf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.1 * (hi - lo), 0.0, 0.5, 0.0, hi, 0.6, 0.5, 0.0]
    pwf.ScalarRangeInitialized = 1
    display.SetScalarBarVisibility(view, True)
    ps.Render(view)
    _done.add("setup")


def capture():
    missing = {"fill_screen", "setup"} - _done
    if missing:
        raise RuntimeError("not captured: %s failed" % ", ".join(sorted(missing)))
    box = convert(os.environ["GUI_SCREENSHOT_XWD"], os.environ["GUI_SCREENSHOT_OUT"])
    with open(os.environ["GUI_SCREENSHOT_OUT"] + ".done", "w") as f:
        f.write("%d %d %d %d\n" % box)


def capture_as(name, box=None, scale=1):
    """Like capture(), into $GUI_SCREENSHOT_DIR/name: the box (x, y, w, h) of the screen or the
    lit part, every scale-th pixel (scale 2: half size) for a modest file."""
    missing = {"fill_screen", "setup"} - _done
    if missing:
        raise RuntimeError("not captured: %s failed" % ", ".join(sorted(missing)))
    rgb = read_xwd(os.environ["GUI_SCREENSHOT_XWD"])
    x, y, w, h = box or window_box(rgb)
    out = os.path.join(os.environ["GUI_SCREENSHOT_DIR"], name)
    write_png(rgb[y:y + h:scale, x:x + w:scale], out)
    with open(out + ".done", "w") as f:
        f.write("%d %d %d %d\n" % (x, y, w, h))


def move_window(prefix, x, y, w, h):
    """Moves and resizes the top-level windows whose title starts with prefix (e.g. the Timer
    Log dialog), as fill_screen() does the main window."""
    import ctypes

    x11 = ctypes.CDLL("libX11.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XDefaultRootWindow.restype = ctypes.c_ulong
    x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x11.XQueryTree.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_ulong),
                               ctypes.POINTER(ctypes.c_ulong),
                               ctypes.POINTER(ctypes.POINTER(ctypes.c_ulong)),
                               ctypes.POINTER(ctypes.c_uint)]
    x11.XFetchName.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_char_p)]
    x11.XMoveResizeWindow.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_int,
                                      ctypes.c_uint, ctypes.c_uint]
    x11.XSync.argtypes = [ctypes.c_void_p, ctypes.c_int]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x11.XFree.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(None)
    if not display:
        raise RuntimeError("cannot open the X display")
    moved = 0
    try:
        root, parent = ctypes.c_ulong(), ctypes.c_ulong()
        children, count = ctypes.POINTER(ctypes.c_ulong)(), ctypes.c_uint()
        x11.XQueryTree(display, x11.XDefaultRootWindow(display), ctypes.byref(root),
                       ctypes.byref(parent), ctypes.byref(children), ctypes.byref(count))
        for i in range(count.value):
            name = ctypes.c_char_p()
            if x11.XFetchName(display, children[i], ctypes.byref(name)) and name.value:
                if name.value.startswith(prefix.encode()):
                    x11.XMoveResizeWindow(display, children[i], x, y, w, h)
                    moved += 1
                x11.XFree(name)
        if children:
            x11.XFree(children)
        x11.XSync(display, 0)
    finally:
        x11.XCloseDisplay(display)
    if not moved:
        raise RuntimeError("no window titled %r found" % prefix)


def click(x, y):
    """A real mouse click at screen position (x, y) through the XTest extension: a combo box
    opens its popup only for a click that comes from the X server."""
    import ctypes

    x11 = ctypes.CDLL("libX11.so.6")
    xtst = ctypes.CDLL("libXtst.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XFlush.argtypes = x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    xtst.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                          ctypes.c_ulong]
    xtst.XTestFakeButtonEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
    display = x11.XOpenDisplay(None)
    if not display:
        raise RuntimeError("cannot open the X display")
    try:
        xtst.XTestFakeMotionEvent(display, -1, x, y, 0)
        xtst.XTestFakeButtonEvent(display, 1, 1, 0)
        xtst.XTestFakeButtonEvent(display, 1, 0, 50)
        x11.XFlush(display)
    finally:
        x11.XCloseDisplay(display)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 7):
        sys.exit(__doc__)
    box = tuple(int(v) for v in sys.argv[3:7]) or None
    print("wrote %s (x y w h = %s)" % (sys.argv[2], convert(sys.argv[1], sys.argv[2], box)))
