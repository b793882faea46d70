"""The GL layer: contexts, shaders, render targets and the renderer that draws a scene.

``context`` is the one place that creates moderngl contexts (EGL headless, or a window's);
``shaders`` is the cached loader of the GLSL files in ``freeform/shaders``; ``target`` is a
colour framebuffer with its coverage buffer; ``renderer`` prepares a scene and draws a tile of a
view into a target; ``offscreen`` renders views tile by tile to numpy and streams PNGs.
"""
