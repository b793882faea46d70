"""The viewer measured: its sections of ``freeform bench`` (``sections.SECTIONS``, passed to
``freeform.bench.run.run_bench`` by the command line).

``frames`` measures the live viewer's frame times in a real window; ``live`` its per-frame
update and upload for every style; ``wallpaper`` its drawing of a periodic design.
"""
