"""The viewer measured (sections of ``freeform bench``).

``frames`` measures the live viewer's frame times in a real window; ``live`` its per-frame
update and upload for every style; ``wallpaper`` its drawing of a periodic design.
"""
