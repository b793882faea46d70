"""Periodic designs drawn as wallpaper: one period on the GPU, many copies.

``stamped`` draws a wallpaper as GL instances of one period, tile by tile; ``period_texture``
draws periods a few pixels across from one period's image; ``live`` is the viewer's live
wallpaper, where a τ/θ frame uploads one period and a pan uploads only the copies' offsets.
"""
