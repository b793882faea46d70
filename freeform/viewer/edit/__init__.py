"""The viewer's edit mode: mouse and keys → edits of the design on screen.

``editor`` turns input into edits of the complex (``engine.complex.triangulation.edits``);
``carrier`` maps between the complex's own drawing and the picture of its packing.
"""
