"""`freeform bench`: measured numbers, never assumed (the --json layout in the README).

The report is a table of sections (``run.SECTIONS``, each a :class:`section.Section`: what it
measures, how it prints), run by ``run.run_bench``:

- ``pack`` (:mod:`.pack`): circle packing + layout time and worst angle-sum error for Delaunay
  complexes of 1k, 10k, 100k points with Newton, and Collins–Stephenson at 1k and 3k (the
  reference);
- ``update`` (:mod:`.update`): the per-frame τ/θ re-evaluation (median of ≥ 50 updates after a
  warm-up) for designs of about 1,000 and 10,000 rosettes;
- ``render`` (:mod:`.render`): frame rates of the live drawing, every style (skipped, with the
  reason, when there is no GL);
- ``viewer``, ``live``, ``live_wallpaper``: the viewer's own sections
  (:mod:`freeform.viewer.bench`), passed in by the command line (the benchmarks sit below the
  viewer and never import it): its frame times in a real window, its per-frame update+upload
  for every style, auto τ and a gadget design, and its drawing of a torus at four zooms;
- ``edit`` (:mod:`.edit`): the viewer editor's rebuild per edit at 1,000 points;
- ``scale`` (:mod:`.scale`, a subprocess per case with its peak memory): packing at 300k and 1M
  circles (more ``pack`` rows), ``structure`` at 10k and 100k rosettes, ``designfile`` size and
  write/read times at 20k points;
- ``sphere`` (:mod:`.sphere`): packing 10k circles in the unit disk and on the sphere;
  ``sphere_motifs`` (:mod:`.sphere_motifs`): structure and τ/θ update at 1,000 rosettes;
- ``region`` (:mod:`.region`): a star region's complex and its shape and formula packings;
- ``video`` (:mod:`.video`): a 10 s loop at 1080p30 of 300 rosettes, rendered and encoded;
- ``wallpaper`` (:mod:`.wallpaper`): 8×8 to 64×64 periods and ``--window 0,0,2000,2000`` at
  1600², time and peak memory;
- ``globe`` (:mod:`.globe`): frame time of a turning 300- and 1,000-rosette globe at 1280×720.

``--quick`` shrinks every size (for smoke tests); the numbers are then not the targets'.
"""
