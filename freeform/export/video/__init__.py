"""``freeform video``: the τ/θ animation rendered headlessly as a seamless loop.

``loop`` renders the frames of a plane or disk design, ``globe`` those of a turning globe, and
``encoders`` writes them as MP4 (through imageio-ffmpeg's ffmpeg), GIF or WebP.
"""
