"""Shared by the render scripts: render a VTK window off screen and save it as PNG."""
import vtk


def save_png(window, path):
    """Render `window` and write what it shows to `path` (PNG)."""
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
