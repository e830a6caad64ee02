"""The bundled demo volume (Data/demo_volume.vti) as the rendering scripts of
Data/ read and image it: the point array "rho", looking along +Y, square images."""

from plugin_script import with_properties


def demo_volume(path):
    """The demo volume's reader, "rho" only, updated."""
    from paraview.simple import XMLImageDataReader
    reader = XMLImageDataReader(FileName=[path])
    reader.PointArrayStatus = ["rho"]
    reader.UpdatePipeline()
    return reader


def demo_image(img, resolution, **properties):
    """img (a Schlieren Image on the demo volume) with the density "rho", the view
    along +Y, resolution pixels per side, then properties."""
    img.Density = ["POINTS", "rho"]
    img.ViewAxis = "+Y"
    img.ImageResolution = [resolution, resolution]
    return with_properties(img, properties)
